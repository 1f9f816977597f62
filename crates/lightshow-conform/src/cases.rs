//! The registered cases.

use glam::Vec3;

use super::compare::Tolerance;
use super::renderers::FlatRenderer;
use super::{Case, CaseOutput, Measured};
use crate::Result;
use crate::camera_frame::camera_frame;
use lightshow::gpu::{Access, ClearValue, GpuContext};
use lightshow::graph::{FrameGraph, GraphCache, QueueType};
use lightshow::reference::colour::rgba8;
use lightshow::reference::raster::{FlatTriangle, rasterize};
use lightshow::render::{OffscreenTarget, SceneRenderer};
use lightshow::showcase::default_scene;

static CASES: &[Case] = &[
    Case {
        name: "clear_colour",
        summary: "a cleared RGBA8 target reads back as the clear colour, converted to UNORM",
        tolerance_reason: "exact: clear values k/255 convert to code k on any conforming device",
        measured: Measured::EXACT,
        run: clear_colour,
    },
    Case {
        name: "flat_triangles",
        summary: "flat triangles (large, thin, off-screen-crossing, sharing an edge) against the reference rasterizer",
        tolerance_reason: "exact on pixels whose centre is over one sub-pixel step from every edge; \
                           those within a step may go either way with vertex snapping and are skipped",
        measured: Measured::EXACT,
        run: flat_triangles,
    },
    Case {
        name: "depth_test",
        summary: "overlapping and interpenetrating triangles drawn in mixed order keep the nearest fragment (LESS); \
                  a triangle drawn twice in two colours keeps the first (an exact tie)",
        tolerance_reason: "exact on certain pixels; pixels near edges, or where different surfaces' depths lie within \
                           1e-4, are skipped (an exact tie is compared: invariance gives both draws the same depth)",
        measured: Measured::EXACT,
        run: depth_test,
    },
    Case {
        name: "default_scene",
        summary: "the built-in scene (textured, mipmapped, lit, depth-tested) matches its stored golden",
        tolerance_reason: "on the golden's driver (lavapipe, Mesa 22.3.x) 1 code and no outliers (measured 1, one \
                           pixel, since the mesh shaders grew PBR: LLVM rounds the same formulas a little \
                           differently in a longer shader); a point release built on another LLVM may too. On other drivers up to 16 \
                           codes on up to 1% of pixels, a smoke test only: they may differ in LOD selection \
                           (mipmapPrecisionBits is only 4), anisotropic footprints and silhouette pixels, and the \
                           technique cases are the real checks there",
        measured: Measured::codes(1),
        run: default_scene_golden,
    },
    Case {
        name: "post_grayscale",
        summary: "a multi-pass frame graph (scene -> grayscale post pass rewriting its HDR image -> readback) matches the CPU \
                  grayscale of the scene rendered alone",
        tolerance_reason: "1 code: the GPU evaluates the luma dot product in float with its own rounding order",
        measured: Measured::codes(1),
        run: super::graph_cases::post_grayscale,
    },
    Case {
        name: "mip_chain_blit",
        summary: "a mip chain built by per-level frame-graph blit passes: each level is the 2x2 box filter of the \
                  level above it",
        tolerance_reason: "1 code per level: a linear 2:1 blit averages the same 4 texels, and Vulkan does not fix \
                           the rounding (lavapipe rounds up where the box filter rounds half up); each level is \
                           checked against the box filter of the device's previous level, so errors cannot \
                           accumulate down the chain",
        measured: Measured::codes(1),
        run: super::graph_cases::mip_chain_blit,
    },
    Case {
        name: "mip_chain_compute",
        summary: "a 64x32 sRGB mip chain made entirely by the compute downsample, as CPU devices prefer: each level \
                  the box filter, in linear light, of the level above",
        tolerance_reason: "1 code per level: float accumulation order and the final rounding differ from the CPU",
        measured: Measured::codes(1),
        run: super::graph_cases::mip_chain_compute,
    },
    Case {
        name: "mip_chain_npot",
        summary: "a 37x23 mip chain: odd levels by the compute downsample (every covered texel, partial ones \
                  weighted), even ones by blits, each level checked against the CPU box filter of the level above",
        tolerance_reason: "1 code per level: float accumulation order and the final rounding differ from the CPU",
        measured: Measured::codes(1),
        run: super::graph_cases::mip_chain_npot,
    },
    Case {
        name: "mip_chain_srgb_npot",
        summary: "a 29x19 sRGB mip chain, averaged in linear space (blits decode sRGB; the compute pass samples \
                  decoded and encodes before storing through a UNORM view)",
        tolerance_reason: "1 code per level: the GPU's sRGB conversions are exact to within 0.6 codes (Vulkan's \
                           precision rules), plus the final rounding",
        measured: Measured::codes(1),
        run: super::graph_cases::mip_chain_srgb_npot,
    },
    Case {
        name: "mip_chain_3d",
        summary: "a 12x8x6 3D mip chain: even levels blitted, odd ones by the 3D compute downsample, each level \
                  checked against the CPU 3D box filter of the level above",
        tolerance_reason: "1 code per level: float accumulation order and the final rounding differ from the CPU",
        measured: Measured::codes(1),
        run: super::graph_cases::mip_chain_3d,
    },
    Case {
        name: "mip_chain_3d_partial",
        summary: "a 7x5x3 3D mip chain made by the 3D compute downsample: scales of 7/3, 5/2 and 3 in the first step, \
                  so texels cover their sources partly in every direction, each level checked against the CPU 3D box \
                  filter of the level above",
        tolerance_reason: "1 code per level: float accumulation order and the final rounding differ from the CPU",
        measured: Measured::codes(1),
        run: super::graph_cases::mip_chain_3d_partial,
    },
    Case {
        name: "mip_chain_wide",
        summary: "mip chains of a 16-bit UNORM texture (20x12) and a 32-bit float one (13x9, values past 1), made by \
                  blits and by the compute pass storing each format, then by the compute pass alone (its exact \
                  halving on even levels), checked value by value in their own precision against the CPU box \
                  filter of the level above",
        tolerance_reason: "checks: 1 LSB for 16-bit (one rounding of the mean; measured 0.5 LSB), 2e-6 relative for \
                           float (f32 sums of up to 9 weighted texels; measured 8.3e-7); the 8-bit previews get 1 code \
                           (measured 0)",
        measured: Measured::EXACT,
        run: super::graph_cases::mip_chain_wide,
    },
    Case {
        name: "aliased_transients",
        summary: "a frame whose transients alias in memory (the scene copied through two more HDR images, the first and last never live at once) renders pixel for pixel like the same frame without aliasing",
        tolerance_reason: "exact: the same commands on the same device; only memory placement differs",
        measured: Measured::EXACT,
        run: super::graph_cases::aliased_transients,
    },
    Case {
        name: "graph_load_keeps_contents",
        summary: "a second pass draws over the colour attachment a first pass cleared and drew: the graph must \
                  LOAD it (checked in pixels, and the load op it recorded)",
        tolerance_reason: "exact on pixels over one sub-pixel step from every edge, as flat_triangles",
        measured: Measured::EXACT,
        run: super::pass_cases::load_keeps_contents,
    },
    Case {
        name: "graph_storage_same_layout",
        summary: "compute passes write, read-modify-write and read one storage image in GENERAL (no layout \
                  change), then copy it: the graph's same-layout barriers, under synchronization validation",
        tolerance_reason: "exact: 8-bit UNORM values k/255 plus k'/255 store exactly",
        measured: Measured::EXACT,
        run: super::pass_cases::storage_same_layout,
    },
    Case {
        name: "texture_filter_nearest",
        summary: "nearest filtering, no mips, on a plane tilted to the horizon under repeat, mirrored repeat, \
                  clamp to edge and clamp to border (white)",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::EXACT,
        run: super::texture_cases::filter_nearest,
    },
    Case {
        name: "texture_filter_bilinear",
        summary: "bilinear filtering, no mips, under each address mode on the tilted plane",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::codes(1),
        run: super::texture_cases::filter_bilinear,
    },
    Case {
        name: "texture_filter_bilinear_nearest_mip",
        summary: "bilinear filtering with the nearest mip level, under each address mode on the tilted plane",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::codes(1),
        run: super::texture_cases::filter_bilinear_nearest_mip,
    },
    Case {
        name: "texture_filter_trilinear",
        summary: "trilinear filtering under each address mode on the tilted plane",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::codes(1),
        run: super::texture_cases::filter_trilinear,
    },
    Case {
        name: "texture_mip_selection",
        summary: "levels of distinct flat colours: the selected level follows the reference band, with LOD bias, \
                  a min LOD clamp and linear mip blending; and with a bias of -0.5 every clear pixel reads the level \
                  the chapter's rule (the integer part of log2 of the texel/pixel ratio) picks",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::EXACT,
        run: super::texture_cases::mip_selection,
    },
    Case {
        name: "texture_affine_vs_perspective",
        summary: "the tilted quad with perspective-correct and with affine mapping (uv*w trick, no noperspective), \
                  each within its own reference bounds, and clearly different from each other",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::codes(1),
        run: super::texture_cases::affine_vs_perspective,
    },
    Case {
        name: "texture_noperspective",
        summary: "the driver's own GLSL `noperspective` interpolation against the affine reference, on a quad \
                  with a vertex left of and below the viewport (lightshow's affine mode does not use it)",
        tolerance_reason: super::texture_cases::LOOKUP_TOLERANCE,
        measured: Measured::EXACT,
        run: super::texture_cases::noperspective,
    },
    Case {
        name: "texture_anisotropy_round_footprint",
        summary: "anisotropic filtering (16) stays close to isotropic trilinear where the footprint is nearly round \
                  (a facing quad), as VK-GL-CTS expects",
        tolerance_reason: "a mean difference under 2 codes, and 8 codes on all but 1% of the quad: a round \
                           footprint leaves an anisotropic filter free only in how it places its samples",
        measured: Measured::EXACT,
        run: super::texture_cases::anisotropy_round_footprint,
    },
    Case {
        name: "texture_anisotropy_quality",
        summary: "the tilted plane's far two thirds supersampled on the CPU (16x16 bilinear lookups of the base \
                  level per pixel: each pixel's area filtered) against the device's trilinear and 16x anisotropic \
                  renders: the default anisotropy of `lightshow render` must be the one nearer this truth",
        tolerance_reason: "a band: neither filter is the box filter of the pixel, so the default's render may sit \
                           60 codes from it on all but 10% of the 546 compared pixels; the checks carry the \
                           measurement: trilinear's mean distance at most 30 codes (the reference and the renders \
                           line up), and the default the filter with the smaller mean distance; measured on \
                           lavapipe: trilinear 10.6 codes, anisotropic 11.6, default 1",
        measured: Measured::codes(48),
        run: super::anisotropy_quality::anisotropy_quality,
    },
    Case {
        name: "texture_anisotropy_grazing",
        summary: "anisotropic filtering (16) on the far two thirds of the tilted plane, against the spec's example \
                  scheme (N = ceil(eta) trilinear samples along the major axis at lambda = log2(rho_max/eta)) computed \
                  on the CPU",
        tolerance_reason: "a band, since the scheme is implementation-dependent: 40 codes per pixel on all but 10% of \
                           pixels, a mean distance of at most 6 codes, and at most 0.6 times the distance of \
                           isotropic trilinear from the scheme (so a filter that is not anisotropic fails); measured \
                           on lavapipe: mean 18.4 against trilinear's 8.4, a known defect",
        measured: Measured::EXACT,
        run: super::texture_cases::anisotropy_grazing,
    },
    Case {
        name: "texture_ramp_1d",
        summary: "a 1D ramp (bright to black) read along one coordinate, bilinear, clamped past both ends",
        tolerance_reason: super::shape_cases::SHAPE_TOLERANCE,
        measured: Measured::EXACT,
        run: super::shape_cases::ramp_1d,
    },
    Case {
        name: "texture_volume_3d",
        summary: "an oblique slice through a 16³ 3D texture, linearly filtered in three dimensions",
        tolerance_reason: super::shape_cases::SHAPE_TOLERANCE,
        measured: Measured::codes(1),
        run: super::shape_cases::volume_3d,
    },
    Case {
        name: "texture_cube_faces",
        summary: "cube-map face selection and orientation: six labelled faces looked up along ±x, ±y, ±z",
        tolerance_reason: super::shape_cases::SHAPE_TOLERANCE,
        measured: Measured::EXACT,
        run: super::shape_cases::cube_faces,
    },
    Case {
        name: "texture_array_layers",
        summary: "2D-array layer selection: tile i reads layer coordinate i + 0.3, which rounds to layer i",
        tolerance_reason: super::shape_cases::SHAPE_TOLERANCE,
        measured: Measured::EXACT,
        run: super::shape_cases::array_layers,
    },
    Case {
        name: "material_texture_mapping",
        summary: "a scene material's mapping (perspective-correct, affine) in the opaque pass, against the same \
                  lookup bounds as the textured quad",
        tolerance_reason: "2 codes beyond the lookup bounds (measured 1), as the other lookups; the bounds are \
                           made in linear light and encoded as the output pass encodes",
        measured: Measured::codes(1),
        run: super::texture_cases::material_mapping,
    },
    Case {
        name: "normal_map_gpu",
        summary: "a normal map built from a height field by the frame-graph compute pass matches the CPU builder \
                  (wrap and clamp edges, two strengths, y inverted)",
        tolerance_reason: "1 code per channel, as the issue asks: float evaluation order and the final rounding",
        measured: Measured::EXACT,
        run: super::shape_cases::normal_map_gpu,
    },
    Case {
        name: "light_point_attenuation",
        summary: "a coloured point light over a floor with three attenuations 1/(a + b d + c d^2), per pixel against the reference",
        tolerance_reason: super::lighting_cases::LIGHTING_TOLERANCE,
        measured: Measured::codes(1),
        run: super::lighting_cases::point_attenuation,
    },
    Case {
        name: "light_spot_falloff",
        summary: "spot lights with the chapter's exponent p = 1, 10, 100 and glTF's inner/outer cone; black outside the cone",
        tolerance_reason: super::lighting_cases::LIGHTING_TOLERANCE,
        measured: Measured::codes(1),
        run: super::lighting_cases::spot_falloff,
    },
    Case {
        name: "light_formula_bounds",
        summary: "lighting at the ends of its formulas' ranges on a floor: a spot cone through both cut-offs, spot \
                  exponents 0 and 1, a point light 0.25 above the floor with 1/(1 + 2d + d^2), a range window's edge, \
                  specular exponents 0 and 1; against the twin and against each formula written out by hand",
        tolerance_reason: super::lighting_cases::LIGHTING_TOLERANCE,
        measured: Measured::codes(1),
        run: super::bounds_cases::light_bounds,
    },
    Case {
        name: "shading_phong_vs_gouraud",
        summary: "a highlight inside one large triangle: present with Phong and Blinn-Phong, absent with Gouraud, each matching its reference",
        tolerance_reason: super::lighting_cases::LIGHTING_TOLERANCE,
        measured: Measured::codes(1),
        run: super::lighting_cases::phong_against_gouraud,
    },
    Case {
        name: "shading_flat",
        summary: "flat shading, one colour per triangle lit at its provoking (first) vertex with the face normal: a \
                  cube under a sun and a 32-triangle floor under a point light, against the reference rasterizer",
        tolerance_reason: super::lighting_cases::LIGHTING_TOLERANCE,
        measured: Measured::EXACT,
        run: super::shading_cases::flat_shading,
    },
    Case {
        name: "shading_exponent_zero",
        summary: "exponents of 0: a spot with p = 0 lights the half-space in front of it and leaves the floor behind \
                  it black; a highlight with m = 0 is full where the reflection faces the eye and absent past it",
        tolerance_reason: super::lighting_cases::LIGHTING_TOLERANCE,
        measured: Measured::codes(1),
        run: super::shading_cases::exponent_zero,
    },
    Case {
        name: "material_combiners",
        summary: "texture stages: modulate, decal, add and replace of a base texture and a stage texture",
        tolerance_reason: "1 code: the formulas on single-colour textures, rounded once after the sRGB encoding of the \
                           output transform (measured 1)",
        measured: Measured::codes(1),
        run: super::material_cases::combiners,
    },
    Case {
        name: "material_maps",
        summary: "a light map on the second UV set (modulate), a gloss map scaling a highlight, and an emission map, \
                  against the reference",
        tolerance_reason: "1 code beyond bounds made in linear light (measured 0): the reference ± 2^-subTexelPrecisionBits \
                           (filter weights) and 2^-11 relative (the half-float target), through the sRGB encoding, \
                           whose slope near black would otherwise turn a weight's rounding into a dozen codes",
        measured: Measured::EXACT,
        run: super::material_cases::maps,
    },
    Case {
        name: "normal_mapped_bump",
        summary: "a hemisphere bump: a height map made into a normal map by the chapter's builder, lit on a floor \
                  by dot3 bump mapping in tangent space, against Lambert with the bump's analytic normals",
        tolerance_reason: "4 codes (measured 3): the normal map is 8-bit (about 0.4% per component), central \
                           differences approximate the slope and bilinear filtering blends normals; the rim, where \
                           the height field kinks, is skipped",
        measured: Measured::codes(2),
        run: super::material_cases::normal_mapped_bump,
    },
    Case {
        name: "light_types_on_a_sphere",
        summary: "a Phong sphere lit by a directional, a point and a spot (cone) light, against the same lights on \
                  the true sphere, ray cast per pixel",
        tolerance_reason: "2 codes (measured 1): the lighting cases' 2, which already hold the 96x48 tessellation \
                           sitting up to 0.05% of the radius inside the true sphere with interpolated normals; \
                           silhouette pixels are skipped",
        measured: Measured::codes(1),
        run: super::lighting_cases::sphere_lights,
    },
    Case {
        name: "views_side_by_side",
        summary: "two views of the showcase in one frame, each in its half of the target (two opaque passes, \
                  the second keeping the first's pixels), against each view rendered alone",
        tolerance_reason: "2 codes, and up to 1% of pixels beyond (measured: 81 of 13824 pixels off, by at most 2, \
                           none beyond): the viewport moves vertices by whole pixels, but x0 + (x+1)w/2 rounds in \
                           float differently from (x+1)w/2, and the last bits of interpolated texture coordinates \
                           reach the distant checker's anisotropic, minified lookups; a missing, misplaced or \
                           wrongly cleared view differs on thousands of pixels",
        measured: Measured::codes(2),
        run: super::view_cases::two_views,
    },
    Case {
        name: "cube_face_views",
        summary: "one frame draws the six cube-face views into the layers of a cube-compatible HDR transient; each \
                  layer equals the same view rendered alone into a 2D target, and shows the cube on its axis",
        tolerance_reason: "exact, in half floats: the same pipeline, state and inputs give the same fragments \
                           whichever layer they land in",
        measured: Measured::EXACT,
        run: super::view_cases::cube_face_views,
    },
    Case {
        name: "stencil_flipped_view",
        summary: "view 0 writes stencil 1 where a square lands; view 1 sees its back (front face flipped) through \
                  stencil EQUAL 1 after a depth clear, with the same pipeline: only pixels holding 1 change",
        tolerance_reason: "exact in the HDR image (a selection between two renders of the same pipeline); 1 code \
                           in the 8-bit image, which the GPU's output transform encodes and the CPU twin's is \
                           compared with",
        measured: Measured::EXACT,
        run: super::view_cases::stencil_flipped_view,
    },
    Case {
        name: "output_transform",
        summary: "known linear values (ramps to 4, fine steps, negatives, alpha outside 0..1) in an RGBA16F image \
                  through the output pass with each tone mapping operator, against the twin",
        tolerance_reason: "1 code: the shader's pow and the operators' arithmetic round in float32 with the \
                           device's precision (GLSL allows pow a few ULP), which can move a value on a code \
                           boundary",
        measured: Measured::codes(1),
        run: super::view_cases::output_transform,
    },
    Case {
        name: "instanced_runs",
        summary: "144 unlit squares whose materials and meshes alternate in scene order, some blended (drawn \
                  later, back to front) and some out of grid order, drawn as one instanced draw per mesh and \
                  material through the draw list: each square lands in its cell in its object's colour",
        tolerance_reason: "1 code: the squares' edges lie on pixel boundaries, half a pixel from every pixel centre, \
                           so coverage is certain; the colour passes through the half-float target and the sRGB \
                           encode, which may round a value on a code boundary either way",
        measured: Measured::EXACT,
        run: super::draw_cases::instanced_runs,
    },
    Case {
        name: "specialised_pipelines",
        summary: "the showcase with a PBR sphere (metallic-roughness, occlusion, normal and emission maps), an \
                  alpha-tested panel, a sphere-mapped ball, a vertex-coloured cube, a skinned panel and a morphed \
                  sphere, so that every material and mesh feature is used by some objects and left out by others, \
                  and lights of every kind but the exponent spot: pipelines specialised per feature set and for \
                  the frame's kinds of light draw what one generic pipeline per shading model draws",
        tolerance_reason: "exact: a specialization constant only removes code whose result the material's own \
                           field (or the light's own kind) would discard, so both pipelines run the same arithmetic on every pixel drawn \
                           (the generic pipeline is itself checked against the CPU twins by every other case)",
        measured: Measured::EXACT,
        run: super::pipeline_cases::specialised_pipelines,
    },
    Case {
        name: "unlit_texel_round_trip",
        summary: "an sRGB texture holding every code, drawn unlit with nearest filtering: decoded by the sampler, \
                  held in linear HDR, encoded by the output transform, each texel comes back as its code",
        tolerance_reason: "1 code: the sampler's sRGB decode is allowed some error by the spec, and the half-float \
                           target rounds the linear value by up to 2^-11 relative",
        measured: Measured::EXACT,
        run: super::view_cases::unlit_texel_round_trip,
    },
    Case {
        name: "fog_linear",
        summary: "linear fog f = (end − z)/(end − start) over radial distance, on a ground plane and boxes at 3 to 20 units (the nearest opting out), against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::linear,
    },
    Case {
        name: "fog_linear_clamped",
        summary: "linear fog from 8 to 14 units in a uniform layer: the classic factor clamped to [0, 1] before the \
                  layer's transmittance multiplies it, nearer than start and past end; by hand and against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::bounds_cases::fog_linear_clamped,
    },
    Case {
        name: "fog_exp",
        summary: "exponential fog f = exp(−density·z) over radial distance, against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::exp,
    },
    Case {
        name: "fog_exp2",
        summary: "exponential-squared fog f = exp(−(density·z)²) over radial distance, against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::exp2,
    },
    Case {
        name: "fog_exp_view_depth",
        summary: "exponential fog over view-space depth instead of radial distance, against the twin (and unlike the radial twin off the view axis)",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::exp_view_depth,
    },
    Case {
        name: "fog_height_from_above",
        summary: "ground fog ρ0·exp(−k·(h − h0)) topped at 1.2, seen from above the layer, integrated in closed form, against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::height_from_above,
    },
    Case {
        name: "fog_height_inside",
        summary: "ground fog seen from inside the layer, with rays along the ground nearly parallel to it, against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::height_inside,
    },
    Case {
        name: "fog_height_uniform",
        summary: "a uniform ground layer (falloff 0) topped at 1.5, where the closed form's x is 0 on every ray and \
                  only its series is defined, against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::height_uniform,
    },
    Case {
        name: "fog_volumes",
        summary: "fog volumes: a box, an overlapping sphere (their depths add) and an ellipsoid, by ray-segment overlap, against the twin",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::volumes,
    },
    Case {
        name: "fog_blob",
        summary: "a drifting fog blob at t = 0 and t = 1.5 s: each against the twin, and the two images differ",
        tolerance_reason: super::fog_cases::FOG_TOLERANCE,
        measured: Measured::codes(1),
        run: super::fog_cases::blob,
    },
    Case {
        name: "mirror_equivalent_to_the_mirrored_scene",
        summary: "a stencil mirror's image (marked, depth reset, the scene through the reflected view with the winding flipped and a clip plane, the tint multiplied in) against a direct render of the scene moved by the chapter's mirror matrix, lights included; the scene without the mirror outside it",
        tolerance_reason: "2 codes, and up to 1% of the mirror's pixels beyond: the reflected view computes \
                           (P·V·M)·(T·p) where the direct render computes (P·V)·(M·T·p), so positions and \
                           interpolants differ in their last bits (a silhouette pixel may go either way); the \
                           tint is multiplied in half floats by the blend unit; the mirror's outline is skipped",
        measured: Measured::codes(1),
        run: super::mirror_cases::equivalent_to_the_mirrored_scene,
    },
    Case {
        name: "mirror_cheap_shading",
        summary: "reflections shaded per vertex (the option for cheaper mirrors): the mirror shows the mirrored scene with its Phong materials drawn Gouraud, the camera's view stays Phong",
        tolerance_reason: "2 codes, and up to 1% of the mirror's pixels beyond: the reflected view computes \
                           (P·V·M)·(T·p) where the direct render computes (P·V)·(M·T·p), so positions and \
                           interpolants differ in their last bits (a silhouette pixel may go either way); the \
                           tint is multiplied in half floats by the blend unit; the mirror's outline is skipped",
        measured: Measured::codes(1),
        run: super::mirror_cases::cheap_shading,
    },
    Case {
        name: "mirror_clip_behind",
        summary: "a box behind the mirror, in front of the reflected camera, is clipped away by the clip distance: the mirror shows the mirrored scene without it",
        tolerance_reason: "2 codes, and up to 1% of the mirror's pixels beyond: the reflected view computes \
                           (P·V·M)·(T·p) where the direct render computes (P·V)·(M·T·p), so positions and \
                           interpolants differ in their last bits (a silhouette pixel may go either way); the \
                           tint is multiplied in half floats by the blend unit; the mirror's outline is skipped",
        measured: Measured::codes(1),
        run: super::mirror_cases::clip_behind_by_clip_distance,
    },
    Case {
        name: "mirror_clip_behind_oblique",
        summary: "the same with Lengyel's oblique near plane (Vulkan's 0..1 depth) instead of a clip distance",
        tolerance_reason: "2 codes, and up to 1% of the mirror's pixels beyond: the reflected view computes \
                           (P·V·M)·(T·p) where the direct render computes (P·V)·(M·T·p), so positions and \
                           interpolants differ in their last bits (a silhouette pixel may go either way); the \
                           tint is multiplied in half floats by the blend unit; the mirror's outline is skipped",
        measured: Measured::codes(1),
        run: super::mirror_cases::clip_behind_by_oblique_near_plane,
    },
    Case {
        name: "mirror_fogged_by_the_whole_path",
        summary: "radial exp fog and a ground layer seen in a mirror match the direct render of the mirrored scene with the same fog: the reflected eye measures eye to mirror to object",
        tolerance_reason: "2 codes, and up to 1% of the mirror's pixels beyond: the reflected view computes \
                           (P·V·M)·(T·p) where the direct render computes (P·V)·(M·T·p), so positions and \
                           interpolants differ in their last bits (a silhouette pixel may go either way); the \
                           tint is multiplied in half floats by the blend unit; the mirror's outline is skipped",
        measured: Measured::codes(1),
        run: super::mirror_cases::fogged_by_the_whole_path,
    },
    Case {
        name: "mirror_recursion_depth_0",
        summary: "two facing mirrors at recursion depth 0 show no reflection: the mirror's own frame, then its opaque tint",
        tolerance_reason: "exact counts: frames of marker colours along the middle row, one per level plus the mirror's own, alternating, ending in the last level's opaque tint; two passes per level",
        measured: Measured::EXACT,
        run: super::mirror_cases::recursion_depth_0,
    },
    Case {
        name: "mirror_recursion_depth_1",
        summary: "two facing mirrors at recursion depth 1 show exactly 1 nested images: 2 alternating frames, then the last level's tint",
        tolerance_reason: "exact counts: frames of marker colours along the middle row, one per level plus the mirror's own, alternating, ending in the last level's opaque tint; two passes per level",
        measured: Measured::EXACT,
        run: super::mirror_cases::recursion_depth_1,
    },
    Case {
        name: "mirror_recursion_depth_2",
        summary: "two facing mirrors at recursion depth 2 show exactly 2 nested images: 3 alternating frames, then the last level's tint",
        tolerance_reason: "exact counts: frames of marker colours along the middle row, one per level plus the mirror's own, alternating, ending in the last level's opaque tint; two passes per level",
        measured: Measured::EXACT,
        run: super::mirror_cases::recursion_depth_2,
    },
    Case {
        name: "mirror_recursion_depth_3",
        summary: "two facing mirrors at recursion depth 3 show exactly 3 nested images: 4 alternating frames, then the last level's tint",
        tolerance_reason: "exact counts: frames of marker colours along the middle row, one per level plus the mirror's own, alternating, ending in the last level's opaque tint; two passes per level",
        measured: Measured::EXACT,
        run: super::mirror_cases::recursion_depth_3,
    },
    Case {
        name: "environment_cube_orientation",
        summary: "a chrome sphere in a cube map of six solid colours: every pixel shows the face its reflected direction (r = d − 2n(d·n)) selects by the spec's table, so each face is hit along its own axis",
        tolerance_reason: "1 code after the sRGB encoding; directions within 1.5 texels of a face edge (seamless filtering blends faces there, and the tessellated normal may cross it) and silhouettes are skipped",
        measured: Measured::codes(1),
        run: super::environment_cases::cube_orientation,
    },
    Case {
        name: "environment_blurred_reflection",
        summary: "the chrome sphere with its lookups 3 mip levels blurrier: the environment gets a full mip chain and the bands where faces blend widen at least threefold, the centre staying pure",
        tolerance_reason: "checks only: counts of blended pixels against the sharp render",
        measured: Measured::EXACT,
        run: super::environment_cases::blurred_reflection,
    },
    Case {
        name: "environment_equirect_to_cube",
        summary: "an equirectangular image holding each texel's direction as colour, resampled into a cube by the compute pass: every cube texel against the bilinear lookup at its direction's equirect coordinates (repeating in longitude)",
        tolerance_reason: "1 code, and the largest linear error within 0.1·2^-subTexelPrecisionBits + 1e-3: filter weights are exact to 2^-subTexelPrecisionBits of neighbouring texels' difference (at most 0.1), and the cube holds half floats",
        measured: Measured::codes(1),
        run: super::environment_cases::equirect_to_cube,
    },
    Case {
        name: "environment_background",
        summary: "the environment drawn behind everything (`--hdri`): an equirectangular image holding each direction as its colour, and every pixel against the colour of its own ray, the rays made from the camera's eye, target, up and field of view alone",
        tolerance_reason: "2 codes: the image is resampled into a 128² half-float cube and looked up bilinearly; over a texel the direction colour departs from linear by about 1e-4, under a code even where sRGB is steepest",
        measured: Measured::codes(2),
        run: super::background_cases::environment_background,
    },
    Case {
        name: "environment_equirect_to_cube_z_up",
        summary: "the same resampling in a +Z-up world (`--up +Z`): the image's +Y stands for world +Z and its +Z for the front (world −Y); every texel against the twin's turned lookup, and the up and front faces' centres against the image's top and front directly",
        tolerance_reason: "as environment_equirect_to_cube; a face's central texel lies within half a texel of its axis, 0.1 in the direction colours",
        measured: Measured::codes(1),
        run: super::environment_cases::equirect_to_cube_z_up,
    },
    Case {
        name: "environment_dynamic_capture",
        summary: "the first frame captures the environment from a point into the cube's six faces (the chrome ball there left out); each face equals a direct render of the same view, and the second frame captures nothing",
        tolerance_reason: "exact in half floats: the same pipelines and state draw the same fragments into a cube layer or a 2D target",
        measured: Measured::EXACT,
        run: super::environment_cases::dynamic_capture,
    },
    Case {
        name: "environment_refraction_slabs",
        summary: "refraction through two tilted slabs (index 1.5, and 0.75 with total internal reflection past 48.6°) in an environment holding each direction as colour: Snell's refracted and the reflected lookups mixed by Schlick's Fresnel, against the twin",
        tolerance_reason: "2 codes: the environment's texels are its exact values only at their centres, and bilinear filtering between them is exact to 2^-subTexelPrecisionBits; slab edges are skipped",
        measured: Measured::codes(1),
        run: super::environment_cases::refraction_slabs,
    },
    Case {
        name: "pbr_clearcoat",
        summary: "KHR_materials_clearcoat: a red dielectric under a coat of factor 0 (which must draw exactly as no coat), then under a glossy coat, an emitting blue one under half a rough coat (the coat darkens the emission too) and gold under a coat of roughness 0.2, under direct lights and in a uniform environment, pixel by pixel against the twin (the coat's GGX lobe replacing factor · F(N·V) of the light under it)",
        tolerance_reason: "as pbr_dielectric_ior: 2 codes and 2% of HDR radiance, from the tessellated sphere's normals on the highlight's flank; silhouettes and grazing views skipped. Coats are at least 0.2 rough under the lights: smoother, the highlight's peak moves by more than that with the tessellation (8% at 0.03)",
        measured: Measured::codes(1),
        run: super::clearcoat_cases::clearcoat,
    },
    Case {
        name: "pbr_dielectric_ior",
        summary: "KHR_materials_ior: dielectric spheres of ior 1, 1.33, 1.5 and 2.5, whose Fresnel F0 is ((ior − 1)/(ior + 1))², under direct lights and in a uniform environment (the split sum), pixel by pixel against the twin",
        tolerance_reason: "as pbr_direct_lights and pbr_white_furnace: 2 codes and 2% of HDR radiance, from the tessellated sphere's normals on the highlight's flank; silhouettes and grazing views skipped",
        measured: Measured::codes(1),
        run: super::pbr_cases::dielectric_ior,
    },
    Case {
        name: "pbr_dielectric_specular",
        summary: "KHR_materials_specular: spheres whose dielectric lobe has weight 0 (over black: every pixel exactly 0), weight 0.5, a yellow tint, a tint of 30 (0.04 · 30 = 1.2, clamped to 1: it must render as a white metal does, within two RGBA16F steps), the same tint over blue (no light left to the diffuse layer, multiple scattering included), and a half-metal with weight and tint, under direct lights and in a uniform environment, pixel by pixel against the twin",
        tolerance_reason: "as pbr_dielectric_ior: 2 codes and 2% of HDR radiance, from the tessellated sphere's normals on the highlight's flank; silhouettes and grazing views skipped",
        measured: Measured::codes(1),
        run: super::specular_cases::dielectric_specular,
    },
    Case {
        name: "pbr_direct_lights",
        summary: "glTF metallic-roughness spheres (a smooth and a rough dielectric, gold, copper) under two directional lights (one a rim light from behind, where Fresnel dominates) and an attenuated point light, pixel by pixel against the twin of the BRDF (GGX, Smith height-correlated visibility, Schlick)",
        tolerance_reason: "2 codes and 2% of HDR radiance: the tessellated sphere's (192×96) interpolated normals lie within 1.5e-4 rad of the analytic sphere's, and on the flank of the tightest highlight (roughness 0.3, GGX falls by 20× per rad there) that moves radiance by up to 0.8% (measured); the silhouette and grazing views (n·v < 0.2) are skipped",
        measured: Measured::codes(1),
        run: super::pbr_cases::direct_lights,
    },
    Case {
        name: "pbr_white_furnace",
        summary: "white metals and dielectrics at roughness 0.1, 0.5 and 1 in a uniform environment of radiance 1 and no lights return 1 (image-based light by the split sum with multiple-scattering compensation), against the twin's table and within 1% of energy conservation",
        tolerance_reason: "2 codes and 2% of radiance: the device's BRDF table (16-bit floats, 256 samples) and the twin's (f32) round differently; the furnace bound allows the split sum's known 1-3% loss at grazing angles",
        measured: Measured::codes(1),
        run: super::pbr_cases::white_furnace,
    },
    Case {
        name: "pbr_smooth_environment",
        summary: "image-based light on three PBR spheres in an environment holding each direction as colour: the device's irradiance and GGX-prefiltered cubes against the twin's integrals of the exact function",
        tolerance_reason: "6 codes and 3% of radiance above 0.25 (0.0075 below): filtered importance sampling reads box-filtered source mips, which lift the environment's minima (a channel near 0 along an axis) by up to 0.005, 5 codes after sRGB encoding at that level; the cubes hold the integrals at texel centres and are filtered between them; the silhouette is skipped",
        measured: Measured::codes(6),
        run: super::pbr_cases::smooth_environment,
    },
    Case {
        name: "gltf_texture_settings",
        summary: "Khronos TextureSettingsTest: wrap modes per axis (repeat, clamp, mirrored repeat) and double- vs single-sided culling show green check marks and never a red X",
        tolerance_reason: "the sign decides: no red pixel, over 1,500 green ones, 40% of them in the test column; beside it the reviewed lavapipe golden within 24 codes on all but 2% of pixels, loose enough for other drivers' filtering. Measured 1 against the golden since the irradiance cube is 16 texels a face (was 32): the cosine-weighted light it holds changes little over a 16-texel face, and its integral costs a quarter",
        measured: Measured::codes(1),
        run: super::gltf_cases::texture_settings,
    },
    Case {
        name: "gltf_texture_coordinates",
        summary: "Khronos TextureCoordinateTest: UV (0,0) is the image's top-left, so each corner label lands in its corner",
        tolerance_reason: "the sign decides: the four label colours' centroids in their quadrants; beside it the reviewed golden within 24 codes on all but 2% of pixels. Measured 1 against the golden since the irradiance cube is 16 texels a face (was 32): the cosine-weighted light it holds changes little over a 16-texel face, and its integral costs a quarter",
        measured: Measured::codes(1),
        run: super::gltf_cases::texture_coordinates,
    },
    Case {
        name: "gltf_vertex_colours",
        summary: "Khronos VertexColorTest: COLOR_0 multiplies the base colour, so the test row's checks come out red and green like the sample row's",
        tolerance_reason: "the sign decides: red and green pixels in the test row within 25% of the sample row's; beside it the reviewed golden within 24 codes on all but 2% of pixels. Measured 1 against the golden since the irradiance cube is 16 texels a face (was 32): the cosine-weighted light it holds changes little over a 16-texel face, and its integral costs a quarter",
        measured: Measured::codes(1),
        run: super::gltf_cases::vertex_colours,
    },
    Case {
        name: "gltf_texture_encodings",
        summary: "Khronos TextureEncodingTest: base colour and emissive textures sampled as sRGB, metallic-roughness as linear, PNG gAMA and ICC chunks ignored: every textured sphere matches its row's factor sphere",
        tolerance_reason: "6 codes (14 for the metal row, whose reflections differ per column's view direction): a wrong transfer function moves the greens by ~40; beside it the reviewed golden within 24 codes on all but 2% of pixels. Measured 1 since the environment cube's mips are made by a compute pass on CPU devices, which rounds to half floats as the shader does, not as lavapipe's blit",
        measured: Measured::codes(1),
        run: super::gltf_cases::texture_encodings,
    },
    Case {
        name: "environment_sphere_map",
        summary: "the classic sphere map made from a six-colour cube, texel by texel against the twin: the direction a mirrored ball seen from +Z reflects at each texel, with the chapter's baked specular highlight",
        tolerance_reason: "1 code after the sRGB encoding; texels within 1.5 cube texels of a face edge, and at the disc's rim, are skipped",
        measured: Measured::codes(1),
        run: super::environment_cases::sphere_map,
    },
    Case {
        name: "environment_sphere_lookup",
        summary: "a chrome ball looking up the sphere map the classic way, by its view-space reflection: against a bilinear lookup of the map the device made at the coordinates the twin gives",
        tolerance_reason: "2 codes: the tessellated ball's interpolated normals lie within 1e-3 of the analytic sphere's; the silhouette and texels where two faces meet in the map are skipped",
        measured: Measured::codes(1),
        run: super::environment_cases::sphere_lookup,
    },
];

/// Every case, in a stable order.
pub fn registry() -> &'static [Case] {
    CASES
}

const WIDTH: u32 = 64;
const HEIGHT: u32 = 48;

fn clear_colour(ctx: &GpuContext) -> Result<CaseOutput> {
    let target = OffscreenTarget::new(ctx, WIDTH, HEIGHT)?;
    let colour = [51.0 / 255.0, 102.0 / 255.0, 204.0 / 255.0, 1.0];
    let mut graph = FrameGraph::new(WIDTH, HEIGHT);
    let mut output = target.import_colour(&mut graph);
    graph
        .pass("clear", QueueType::Graphics)
        .clear(&mut output, Access::ColourAttachment, ClearValue::Colour(colour))
        .record(|_| Ok(()));
    target.add_readback_pass(&mut graph, output);
    graph.execute(ctx, &mut GraphCache::default())?;
    Ok(CaseOutput {
        expected: image::RgbaImage::from_pixel(WIDTH, HEIGHT, image::Rgba(rgba8(colour))),
        actual: target.rgba8(),
        certain: None,
        bounds: None,
        tolerance: Tolerance::EXACT,
        checks: Vec::new(),
        notes: Vec::new(),
    })
}

fn tri(a: [f32; 3], b: [f32; 3], c: [f32; 3], colour: [u8; 4]) -> FlatTriangle {
    FlatTriangle {
        positions: [a, b, c].map(Vec3::from),
        colour,
    }
}

fn compare_flat(ctx: &GpuContext, triangles: &[FlatTriangle], depth_test: bool) -> Result<CaseOutput> {
    let clear = [16, 16, 32, 255];
    let target = OffscreenTarget::new(ctx, WIDTH, HEIGHT)?;
    let actual = FlatRenderer::new(ctx)?.render(ctx, &target, clear, triangles, depth_test)?;
    let bits = ctx.capabilities().sub_pixel_precision_bits;
    let reference = rasterize(WIDTH, HEIGHT, clear, triangles, depth_test, bits);
    Ok(CaseOutput {
        expected: reference.image,
        actual,
        certain: Some(reference.certain),
        bounds: None,
        tolerance: Tolerance::EXACT,
        checks: Vec::new(),
        notes: Vec::new(),
    })
}

fn flat_triangles(ctx: &GpuContext) -> Result<CaseOutput> {
    let triangles = [
        // Large, clockwise on screen.
        tri(
            [-0.9, -0.8, 0.5],
            [0.7, -0.3, 0.5],
            [-0.2, 0.9, 0.5],
            [230, 60, 40, 255],
        ),
        // Counter-clockwise (no culling), crossing the right and bottom edges.
        tri(
            [0.5, 0.2, 0.5],
            [1.4, 1.3, 0.5],
            [1.3, 0.1, 0.5],
            [40, 200, 90, 255],
        ),
        // A sliver.
        tri(
            [-1.0, 0.95, 0.5],
            [1.0, 0.9, 0.5],
            [1.0, 0.93, 0.5],
            [250, 250, 60, 255],
        ),
        // Two triangles sharing an edge: a quad, each pixel covered once.
        tri(
            [0.1, -0.95, 0.5],
            [0.9, -0.95, 0.5],
            [0.9, -0.45, 0.5],
            [90, 120, 250, 255],
        ),
        tri(
            [0.1, -0.95, 0.5],
            [0.9, -0.45, 0.5],
            [0.1, -0.45, 0.5],
            [200, 90, 220, 255],
        ),
    ];
    compare_flat(ctx, &triangles, false)
}

fn depth_test(ctx: &GpuContext) -> Result<CaseOutput> {
    let triangles = [
        // Near, drawn first: later, farther triangles must not overwrite it.
        tri(
            [-0.8, -0.8, 0.2],
            [0.4, -0.6, 0.2],
            [-0.5, 0.6, 0.2],
            [220, 50, 50, 255],
        ),
        tri(
            [-0.6, -0.9, 0.6],
            [0.9, -0.2, 0.6],
            [0.1, 0.9, 0.6],
            [50, 200, 60, 255],
        ),
        // Nearest of all, drawn last.
        tri(
            [-0.2, -0.3, 0.1],
            [0.6, 0.1, 0.1],
            [0.0, 0.7, 0.1],
            [60, 80, 230, 255],
        ),
        // Interpenetrating pair: depth varies across each, so they cross along a line.
        tri(
            [-1.0, 0.5, 0.05],
            [1.0, 0.5, 0.9],
            [0.0, 1.0, 0.05],
            [240, 200, 60, 255],
        ),
        tri(
            [-1.0, 0.6, 0.9],
            [1.0, 0.6, 0.05],
            [0.0, 0.95, 0.9],
            [60, 220, 220, 255],
        ),
        // An exact tie: one triangle drawn twice in two colours; LESS keeps the first.
        tri(
            [-0.95, -0.95, 0.3],
            [-0.3, -0.95, 0.15],
            [-0.95, -0.35, 0.45],
            TIE_FIRST,
        ),
        tri(
            [-0.95, -0.95, 0.3],
            [-0.3, -0.95, 0.15],
            [-0.95, -0.35, 0.45],
            [250, 250, 250, 255],
        ),
    ];
    let mut out = compare_flat(ctx, &triangles, true)?;
    // The reference models the tie rather than masking it: its pixels are compared.
    let tie_pixels = out
        .expected
        .pixels()
        .zip(out.certain.as_deref().unwrap_or(&[]))
        .filter(|(p, c)| **c && p.0 == TIE_FIRST)
        .count();
    out.checks.push(super::Check::at_least(
        "tie_pixels_compared",
        tie_pixels as f64,
        40.0,
    ));
    Ok(out)
}

/// The first colour of depth_test's tied pair, which must win.
const TIE_FIRST: [u8; 4] = [250, 140, 30, 255];

/// Size the golden was rendered at.
const GOLDEN_SIZE: (u32, u32) = (320, 240);
const GOLDEN_PNG: &[u8] = include_bytes!("../../../tests/golden/default_scene.png");

fn default_scene_golden(ctx: &GpuContext) -> Result<CaseOutput> {
    let scene = default_scene();
    let target = OffscreenTarget::new(ctx, GOLDEN_SIZE.0, GOLDEN_SIZE.1)?;
    let mut renderer = SceneRenderer::new(ctx, &scene)?;
    let (actual, _) = camera_frame(ctx, &mut renderer, &scene, target)?;
    let expected = image::load_from_memory(GOLDEN_PNG)
        .expect("the embedded golden is a valid PNG")
        .to_rgba8();
    // The golden's own driver must reproduce it; elsewhere it is a smoke test (the
    // technique cases carry the verdict there), with room for LOD and footprint differences.
    let (tolerance, note) = if super::is_reference_driver(ctx.device_info()) {
        (
            Tolerance {
                max_channel_error: 1,
                max_outliers: 0,
            },
            "the golden's driver: 1 code, no outliers",
        )
    } else {
        (
            Tolerance {
                max_channel_error: 16,
                max_outliers: (GOLDEN_SIZE.0 * GOLDEN_SIZE.1 / 100) as usize,
            },
            "another driver than the golden's: 16 codes on up to 1% of pixels (a smoke test)",
        )
    };
    let mut out = CaseOutput::images(expected, actual, tolerance);
    out.notes.push(note.into());
    Ok(out)
}
