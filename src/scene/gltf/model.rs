//! The imported model: the node hierarchy of the default scene, its skins and animations,
//! and the [`Scene`] it poses at any time.

use std::collections::HashMap;

use glam::{Mat4, Quat, Vec3};

use super::GltfError;
use super::accessor::{Buffers, read_floats, read_vectors};
use super::animation::{Animation, Channel, Interpolation, Property, Trs};
use super::material::{TextureMaker, default_material, material};
use super::mesh::primitive_mesh;
use super::resources::{Images, LoadContext};
use crate::scene::{
    Attenuation, Camera, Deformation, Environment, EnvironmentSource, Fog, Light, LightKind, Mesh, Object,
    Reflections, Scene, SpotFalloff, Tonemap, UpAxis, preetham_sky,
};

/// One node of the default scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Its name (may be empty).
    pub name: String,
    /// Its parent among the nodes.
    pub parent: Option<usize>,
    /// Its rest transform, as translation, rotation and scale.
    pub rest: Trs,
    /// A matrix instead of TRS (not animatable).
    pub matrix: Option<Mat4>,
    /// The scene objects it places (one per primitive of its mesh, and per instance under
    /// `EXT_mesh_gpu_instancing`).
    pub objects: Vec<usize>,
    /// Each object's transform within the node (beside `objects`): the identity, or its
    /// instance's translation · rotation · scale under `EXT_mesh_gpu_instancing`.
    pub object_offsets: Vec<Mat4>,
    /// The skin its mesh is bound to, as (skin index into the model's skins).
    pub skin: Option<usize>,
    /// Its mesh's rest morph weights.
    pub weights: Vec<f32>,
    /// A KHR light it holds, as an index into the scene's lights.
    pub light: Option<usize>,
}

/// A skin: its joints (node indices) and their inverse bind matrices.
#[derive(Debug, Clone, PartialEq)]
struct Skin {
    joints: Vec<usize>,
    inverse_bind: Vec<Mat4>,
}

/// A glTF file imported: its scene at rest and what poses it.
#[derive(Debug, Clone)]
pub struct GltfModel {
    /// The scene at rest (time 0 of no animation).
    pub scene: Scene,
    /// The nodes of the default scene, parents before children.
    pub nodes: Vec<Node>,
    /// The file's animations.
    pub animations: Vec<Animation>,
    skins: Vec<Skin>,
    /// Every camera of the default scene: its node, projection and name, in node order.
    cameras: Vec<(usize, Camera, String)>,
    /// The camera [`GltfModel::pose`] places (an index into `cameras`); `None`: the scene's
    /// camera as it is (framed, or set by the caller).
    camera: Option<usize>,
    /// The headlight's index in the scene's lights, when the default lighting applies.
    headlight: Option<usize>,
    /// The model's bounds at rest (world space).
    pub bounds: (Vec3, Vec3),
}

fn trs(node: &gltf::Node<'_>) -> (Trs, Option<Mat4>) {
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = Mat4::from_cols_array_2d(&matrix);
            let (scale, rotation, translation) = m.to_scale_rotation_translation();
            (
                Trs {
                    translation,
                    rotation,
                    scale,
                },
                Some(m),
            )
        }
        gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => (
            Trs {
                translation: Vec3::from(translation),
                rotation: Quat::from_array(rotation),
                scale: Vec3::from(scale),
            },
            None,
        ),
    }
}

fn local(t: &Trs) -> Mat4 {
    Mat4::from_scale_rotation_translation(t.scale, t.rotation, t.translation)
}

/// Builds the model from a parsed document and its loaded buffers and images.
pub(super) fn build(
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    images: &Images,
    ctx: &LoadContext<'_>,
) -> Result<GltfModel, GltfError> {
    let file = ctx.file;
    // By index, for extensions that name accessors in their JSON (EXT_mesh_gpu_instancing).
    let document_accessors: Vec<gltf::Accessor<'_>> = document.accessors().collect();
    let buffers = Buffers {
        data: buffers,
        file,
        budget: ctx.budget,
    };
    let invalid = |object: String, problem: String| GltfError::Invalid {
        file: file.to_string(),
        object,
        problem,
    };
    let mut textures = TextureMaker::new(images, file, ctx.budget);
    let mut materials = Vec::new();
    for m in document.materials() {
        materials.push(material(document, &m, &mut textures)?);
    }
    let default_material_index = materials.len();
    materials.push(default_material());

    let gltf_scene = match &ctx.options.scene {
        None => document
            .default_scene()
            .or_else(|| document.scenes().next())
            .ok_or_else(|| invalid("the file".into(), "it holds no scene".into()))?,
        Some(choice) => {
            let found = document.scenes().find(|s| match choice {
                crate::files::SceneChoice::Index(i) => s.index() == *i,
                crate::files::SceneChoice::Name(name) => s.name() == Some(name.as_str()),
            });
            found.ok_or_else(|| {
                let scenes: Vec<String> = document
                    .scenes()
                    .map(|s| match s.name() {
                        Some(name) => format!("{} `{name}`", s.index()),
                        None => s.index().to_string(),
                    })
                    .collect();
                let wanted = match choice {
                    crate::files::SceneChoice::Index(i) => format!("scene {i}"),
                    crate::files::SceneChoice::Name(name) => format!("scene `{name}`"),
                };
                invalid(
                    wanted,
                    format!("the file has no such scene; its scenes: {}", scenes.join(", ")),
                )
            })?
        }
    };

    // Nodes of the default scene, parents first.
    let mut order: Vec<(gltf::Node<'_>, Option<usize>)> = Vec::new();
    let mut stack: Vec<(gltf::Node<'_>, Option<usize>)> = gltf_scene.nodes().map(|n| (n, None)).collect();
    stack.reverse();
    let mut seen = vec![false; document.nodes().count()];
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut seen[node.index()], true) {
            return Err(invalid(
                format!("node {}", node.index()),
                "it is reached twice: the hierarchy is not a tree".into(),
            ));
        }
        let me = order.len();
        order.push((node.clone(), parent));
        let mut children: Vec<_> = node.children().map(|c| (c, Some(me))).collect();
        children.reverse();
        stack.extend(children);
    }
    let slot_of: HashMap<usize, usize> = order
        .iter()
        .enumerate()
        .map(|(i, (n, _))| (n.index(), i))
        .collect();

    // Rest world transforms, for bounds, flipped windings and the default camera.
    let mut nodes = Vec::new();
    let mut world = Vec::new();
    for (node, parent) in &order {
        let (rest, matrix) = trs(node);
        let m = matrix.unwrap_or_else(|| local(&rest));
        if !m.is_finite() {
            return Err(invalid(
                format!("node {}", node.index()),
                "its transform is not finite".into(),
            ));
        }
        world.push(parent.map_or(m, |p| world[p] * m));
        nodes.push(Node {
            name: node.name().unwrap_or_default().to_string(),
            parent: *parent,
            rest,
            matrix,
            objects: Vec::new(),
            object_offsets: Vec::new(),
            skin: None,
            weights: node
                .weights()
                .or_else(|| node.mesh().and_then(|m| m.weights()))
                .map(<[f32]>::to_vec)
                .unwrap_or_default(),
            light: None,
        });
    }

    // KHR_materials_variants: the variant asked for, by its index among the file's.
    let variant = match &ctx.options.variant {
        None => None,
        Some(name) => {
            let names: Vec<String> = document
                .variants()
                .into_iter()
                .flatten()
                .map(|v| v.name().to_string())
                .collect();
            let index = names.iter().position(|n| n == name).ok_or_else(|| {
                invalid(
                    format!("material variant `{name}`"),
                    if names.is_empty() {
                        "the file has no KHR_materials_variants".into()
                    } else {
                        format!("the file has no such variant; its variants: {}", names.join(", "))
                    },
                )
            })?;
            Some(index as u32)
        }
    };
    let mut meshes: Vec<Mesh> = Vec::new();
    let mut mesh_of: HashMap<(usize, usize, bool), usize> = HashMap::new();
    let mut objects = Vec::new();
    let mut skins = Vec::new();
    let mut skin_slot: HashMap<usize, usize> = HashMap::new();
    let mut lights = Vec::new();
    let mut cameras = Vec::new();
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for (slot, (node, _)) in order.iter().enumerate() {
        if let Some(c) = node.camera() {
            let name = c
                .name()
                .or(node.name())
                .map_or_else(|| format!("camera {}", cameras.len()), str::to_string);
            cameras.push((slot, camera_of(&c), name));
        }
        if let Some(light) = node.light() {
            lights.push(light_of(&light));
            nodes[slot].light = Some(lights.len() - 1);
        }
        let Some(mesh) = node.mesh() else { continue };
        if let Some(skin) = node.skin() {
            let index = match skin_slot.get(&skin.index()) {
                Some(&i) => i,
                None => {
                    let joints: Vec<usize> = skin
                        .joints()
                        .map(|j| {
                            slot_of.get(&j.index()).copied().ok_or_else(|| {
                                invalid(
                                    format!("skin {}", skin.index()),
                                    format!("joint node {} is not in the scene", j.index()),
                                )
                            })
                        })
                        .collect::<Result<_, _>>()?;
                    let inverse_bind = match skin.inverse_bind_matrices() {
                        Some(a) => read_vectors::<16>(&a, &buffers, "inverseBindMatrices")?
                            .into_iter()
                            .map(|m| Mat4::from_cols_array(&m))
                            .collect(),
                        None => vec![Mat4::IDENTITY; joints.len()],
                    };
                    if inverse_bind.len() < joints.len() || inverse_bind.iter().any(|m| !m.is_finite()) {
                        return Err(invalid(
                            format!("skin {}", skin.index()),
                            "its inverse bind matrices are fewer than its joints or not finite".into(),
                        ));
                    }
                    skins.push(Skin { joints, inverse_bind });
                    skin_slot.insert(skin.index(), skins.len() - 1);
                    skins.len() - 1
                }
            };
            nodes[slot].skin = Some(index);
        }
        for instance in instance_transforms(node, &document_accessors, &buffers, file)? {
            let placed = world[slot] * instance;
            // A negative determinant mirrors the mesh: its windings flip.
            let flipped = placed.determinant() < 0.0;
            for primitive in mesh.primitives() {
                // The variant's material where the primitive maps one, else its own.
                let chosen = variant.and_then(|v| {
                    primitive
                        .mappings()
                        .find(|m| m.variants().contains(&v))
                        .map(|m| m.material().index())
                });
                let material_index = chosen
                    .unwrap_or_else(|| primitive.material().index())
                    .unwrap_or(default_material_index);
                let key = (mesh.index(), primitive.index(), flipped);
                let mesh_index = match mesh_of.get(&key) {
                    Some(&m) => m,
                    None => {
                        let wants_tangents = materials[material_index].normal_map.is_some()
                            || materials[material_index].clearcoat.normal_map.is_some();
                        let mut m =
                            primitive_mesh(&primitive, &buffers, wants_tangents).map_err(|e| match e {
                                GltfError::Primitive {
                                    file,
                                    primitive,
                                    problem,
                                } => GltfError::Primitive {
                                    file,
                                    primitive,
                                    problem: format!("(mesh {}) {problem}", mesh.index()),
                                },
                                other => other,
                            })?;
                        if let Some(skin) = &m.skin {
                            if nodes[slot].skin.is_none() {
                                log::warn!(
                                    "{file}: mesh {} has joints but its node no skin: drawn unskinned",
                                    mesh.index()
                                );
                            }
                            let joints = nodes[slot].skin.map_or(0, |s| skins[s].joints.len());
                            if nodes[slot].skin.is_some()
                                && skin.joints.iter().flatten().any(|&j| usize::from(j) >= joints)
                            {
                                return Err(invalid(
                                    format!("mesh {}", mesh.index()),
                                    format!("a vertex names a joint past its skin's {joints}"),
                                ));
                            }
                        }
                        if flipped && m.topology == crate::scene::Topology::Triangles {
                            for tri in m.indices.chunks_exact_mut(3) {
                                tri.swap(1, 2);
                            }
                        }
                        meshes.push(m);
                        mesh_of.insert(key, meshes.len() - 1);
                        meshes.len() - 1
                    }
                };
                for v in &meshes[mesh_index].vertices {
                    let p = placed.transform_point3(v.position);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
                objects.push(Object {
                    mesh: mesh_index,
                    material: material_index,
                    transform: placed,
                });
                nodes[slot].objects.push(objects.len() - 1);
                nodes[slot].object_offsets.push(instance);
            }
        }
    }
    let mut animations = Vec::new();
    for a in document.animations() {
        let mut channels = Vec::new();
        for c in a.channels() {
            let what = format!("animation {} channel {}", a.index(), c.index());
            // The gltf crate's accessors unwrap these, and its validation skips them.
            let json = &document.as_json().animations[a.index()];
            let raw = &json.channels[c.index()];
            let sampler_ok = json
                .samplers
                .get(raw.sampler.value())
                .is_some_and(|s| matches!(s.interpolation, gltf::json::validation::Checked::Valid(_)));
            if raw.target.node.value() >= document.nodes().len()
                || !sampler_ok
                || !matches!(raw.target.path, gltf::json::validation::Checked::Valid(_))
            {
                return Err(invalid(
                    what,
                    "its target node or sampler does not exist, or its path or interpolation is unknown"
                        .into(),
                ));
            }
            let target = c.target();
            let Some(&node) = slot_of.get(&target.node().index()) else {
                continue;
            };
            let property = match target.property() {
                gltf::animation::Property::Translation => Property::Translation,
                gltf::animation::Property::Rotation => Property::Rotation,
                gltf::animation::Property::Scale => Property::Scale,
                gltf::animation::Property::MorphTargetWeights => Property::Weights,
            };
            let sampler = c.sampler();
            let interpolation = match sampler.interpolation() {
                gltf::animation::Interpolation::Step => Interpolation::Step,
                gltf::animation::Interpolation::Linear => Interpolation::Linear,
                gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
            };
            let times = read_floats(&sampler.input(), &buffers, &format!("{what} input"))?;
            let values = read_floats(&sampler.output(), &buffers, &format!("{what} output"))?;
            let keys = times.len();
            let groups = if interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            if keys == 0 || values.len() % (keys * groups) != 0 || times.windows(2).any(|w| w[1] < w[0]) {
                return Err(invalid(
                    what,
                    "its keys are empty, out of order, or do not match its values".into(),
                ));
            }
            channels.push(Channel {
                node,
                property,
                interpolation,
                width: values.len() / (keys * groups),
                times,
                values,
            });
        }
        animations.push(Animation {
            name: a.name().unwrap_or_default().to_string(),
            channels,
        });
    }

    if objects.is_empty() {
        return Err(invalid(
            "the default scene".into(),
            "has nothing to draw: none of its nodes holds a mesh".into(),
        ));
    }
    let camera_view = match cameras.first() {
        Some((slot, projection, _)) => placed_camera(&world[*slot], projection),
        None => framing_camera(lo, hi, 16.0 / 9.0, 0.0, 0.0, UpAxis::Y),
    };
    let mut environment = None;
    let mut headlight = None;
    if lights.is_empty() {
        // The documented default: a headlight and a procedural sky.
        textures
            .textures
            .push(preetham_sky(256, Vec3::new(0.4, 0.7, 0.6), 3.0, 0.5, 0.3));
        environment = Some(Environment {
            source: EnvironmentSource::Equirect(textures.textures.len() - 1),
            size: 128,
            sphere_map: None,
            up: UpAxis::Y,
            background: false,
        });
        lights.push(Light {
            name: "headlight".into(),
            colour: Vec3::splat(2.0),
            kind: LightKind::Directional {
                direction: camera_view.eye - camera_view.target,
            },
            range: None,
        });
        headlight = Some(lights.len() - 1);
    }
    let scene = Scene {
        meshes,
        textures: textures.textures,
        materials,
        objects,
        camera: camera_view,
        lights,
        background: [0.05, 0.05, 0.06, 1.0],
        tonemap: Tonemap::KhronosNeutral,
        fog: Fog::none(),
        mirrors: Vec::new(),
        reflections: Reflections::default(),
        environment,
        deformations: Vec::new(),
    };
    let mut model = GltfModel {
        scene,
        nodes,
        animations,
        skins,
        camera: (!cameras.is_empty()).then_some(0),
        cameras,
        headlight,
        bounds: (lo, hi),
    };
    // Lights placed, skins bound, the rest pose's deformations in place.
    model.scene = model.pose(None, 0.0);
    model
        .scene
        .validate()
        .map_err(|e| invalid("the imported scene".into(), e.to_string()))?;
    Ok(model)
}

/// A camera's projection, as glTF gives it (placed later).
fn camera_of(c: &gltf::Camera<'_>) -> Camera {
    match c.projection() {
        gltf::camera::Projection::Perspective(p) => Camera {
            eye: Vec3::ZERO,
            target: -Vec3::Z,
            up: Vec3::Y,
            fov_y: p.yfov(),
            near: p.znear(),
            far: p.zfar().unwrap_or(p.znear() * 1e5),
            orthographic: None,
        },
        gltf::camera::Projection::Orthographic(o) => Camera {
            eye: Vec3::ZERO,
            target: -Vec3::Z,
            up: Vec3::Y,
            fov_y: 1.0,
            near: o.znear().max(1e-4),
            far: o.zfar(),
            orthographic: Some(o.ymag()),
        },
    }
}

/// `projection` at the node transform `world` (glTF cameras look down their −Z, up +Y).
fn placed_camera(world: &Mat4, projection: &Camera) -> Camera {
    let eye = world.transform_point3(Vec3::ZERO);
    Camera {
        eye,
        target: eye + world.transform_vector3(-Vec3::Z).normalize(),
        up: world.transform_vector3(Vec3::Y).normalize(),
        ..*projection
    }
}

/// A camera looking at the bounds `lo`..`hi` from `yaw` degrees about the `up` axis (for
/// +Y: 0 from +Z, looking down −Z; 90 from +X; see [`UpAxis::orbit_direction`]) and `pitch`
/// degrees above them, as close as it can be while every corner stays in a 45° vertical
/// field of view at `aspect` (width / height), with a 5% margin.
pub fn framing_camera(lo: Vec3, hi: Vec3, aspect: f32, yaw: f32, pitch: f32, up: UpAxis) -> Camera {
    let centre = (lo + hi) / 2.0;
    let fov_y = 45f32.to_radians();
    let (tan_y, tan_x) = ((fov_y / 2.0).tan(), (fov_y / 2.0).tan() * aspect.max(1e-3));
    let back = up.orbit_direction(yaw, pitch);
    let right = up.up().cross(back).normalize();
    let camera_up = back.cross(right);
    // Each corner, in the camera's axes about the centre, must fit at distance d:
    // |x| ≤ tan_x (d − z) and |y| ≤ tan_y (d − z), z towards the camera.
    let mut distance: f32 = 1e-3;
    let mut radius: f32 = 1e-3;
    for i in 0..8 {
        let corner = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        ) - centre;
        let (x, y, z) = (corner.dot(right), corner.dot(camera_up), corner.dot(back));
        distance = distance.max(z + x.abs() / tan_x).max(z + y.abs() / tan_y);
        radius = radius.max(corner.length());
    }
    let distance = distance * 1.05;
    Camera {
        eye: centre + back * distance,
        target: centre,
        up: up.up(),
        fov_y,
        near: (distance - radius * 1.5).max(distance * 1e-3),
        far: distance + radius * 4.0,
        orthographic: None,
    }
}

/// A camera looking at the centre of the bounds `lo`..`hi` from `yaw` and `pitch` degrees
/// (as [`framing_camera`]) at `distance` bounding radii (half the bounds' diagonal) from it,
/// with a 45° vertical field of view: the Khronos render-fidelity convention.
pub fn orbit_camera(lo: Vec3, hi: Vec3, yaw: f32, pitch: f32, distance: f32, up: UpAxis) -> Camera {
    let centre = (lo + hi) / 2.0;
    let radius = ((hi - lo).length() / 2.0).max(1e-3);
    let back = up.orbit_direction(yaw, pitch);
    let d = distance * radius;
    Camera {
        eye: centre + back * d,
        target: centre,
        up: up.up(),
        fov_y: 45f32.to_radians(),
        near: (d - radius * 1.5).max(d * 1e-3),
        far: d + radius * 4.0,
        orthographic: None,
    }
}

fn light_of(light: &gltf::khr_lights_punctual::Light<'_>) -> Light {
    let colour = Vec3::from(light.color()) * light.intensity();
    let inverse_square = Attenuation {
        constant: 0.0,
        linear: 0.0,
        quadratic: 1.0,
    };
    // Placed by the pose; these are the node-space defaults.
    let kind = match light.kind() {
        gltf::khr_lights_punctual::Kind::Directional => LightKind::Directional { direction: Vec3::Z },
        gltf::khr_lights_punctual::Kind::Point => LightKind::Point {
            position: Vec3::ZERO,
            attenuation: inverse_square,
        },
        gltf::khr_lights_punctual::Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => LightKind::Spot {
            position: Vec3::ZERO,
            direction: -Vec3::Z,
            falloff: SpotFalloff::Cone {
                inner: inner_cone_angle,
                outer: outer_cone_angle,
            },
            attenuation: inverse_square,
        },
    };
    Light {
        name: light.name().unwrap_or("light").to_string(),
        colour,
        kind,
        range: light.range(),
    }
}

impl GltfModel {
    /// The scene at `time` seconds of animation `animation` (`None`: the rest pose): node
    /// transforms, skins' joint matrices, morph weights, lights and the camera.
    pub fn pose(&self, animation: Option<usize>, time: f32) -> Scene {
        self.pose_from(animation, time, self.camera)
    }

    /// As [`GltfModel::pose`], seen from the file's camera `camera` (an index into
    /// [`GltfModel::camera_names`]; `None` or out of range: the scene's camera as it is).
    pub fn pose_from(&self, animation: Option<usize>, time: f32, camera: Option<usize>) -> Scene {
        let mut locals: Vec<Trs> = self.nodes.iter().map(|n| n.rest).collect();
        let mut weights: Vec<Vec<f32>> = self.nodes.iter().map(|n| n.weights.clone()).collect();
        let mut animated = vec![false; self.nodes.len()];
        if let Some(a) = animation.and_then(|i| self.animations.get(i)) {
            for c in &a.channels {
                let v = c.sample(time);
                let t = &mut locals[c.node];
                match c.property {
                    Property::Translation => t.translation = Vec3::new(v[0], v[1], v[2]),
                    Property::Rotation => t.rotation = Quat::from_xyzw(v[0], v[1], v[2], v[3]),
                    Property::Scale => t.scale = Vec3::new(v[0], v[1], v[2]),
                    Property::Weights => weights[c.node] = v,
                }
                if c.property != Property::Weights {
                    animated[c.node] = true;
                }
            }
        }
        let mut world: Vec<Mat4> = Vec::with_capacity(self.nodes.len());
        for (i, node) in self.nodes.iter().enumerate() {
            let m = match node.matrix {
                Some(m) if !animated[i] => m,
                _ => local(&locals[i]),
            };
            world.push(node.parent.map_or(m, |p| world[p] * m));
        }
        let mut scene = self.scene.clone();
        scene.deformations.clear();
        for (i, node) in self.nodes.iter().enumerate() {
            for (&o, offset) in node.objects.iter().zip(&node.object_offsets) {
                scene.objects[o].transform = world[i] * *offset;
                let targets = scene.meshes[scene.objects[o].mesh].morph_targets.len();
                let joint_matrices = match node.skin {
                    Some(s) => {
                        let skin = &self.skins[s];
                        let to_object = world[i].inverse();
                        skin.joints
                            .iter()
                            .zip(&skin.inverse_bind)
                            .map(|(&j, ibm)| to_object * world[j] * *ibm)
                            .collect()
                    }
                    None => Vec::new(),
                };
                let mut morph_weights = weights[i].clone();
                morph_weights.resize(targets, 0.0);
                if !joint_matrices.is_empty() || targets > 0 {
                    scene.deformations.push(Deformation {
                        object: o,
                        joint_matrices,
                        morph_weights,
                    });
                }
            }
            if let Some(l) = node.light {
                let light = &mut scene.lights[l];
                let position = world[i].transform_point3(Vec3::ZERO);
                // glTF lights shine down their node's −Z.
                let forward = world[i].transform_vector3(-Vec3::Z).normalize_or_zero();
                light.kind = match light.kind {
                    LightKind::Directional { .. } => LightKind::Directional { direction: -forward },
                    LightKind::Point { attenuation, .. } => LightKind::Point {
                        position,
                        attenuation,
                    },
                    LightKind::Spot {
                        falloff, attenuation, ..
                    } => LightKind::Spot {
                        position,
                        direction: forward,
                        falloff,
                        attenuation,
                    },
                    other => other,
                };
            }
        }
        if let Some((slot, projection, _)) = camera.and_then(|c| self.cameras.get(c)) {
            scene.camera = placed_camera(&world[*slot], projection);
        }
        if let Some(h) = self.headlight {
            scene.lights[h].kind = LightKind::Directional {
                direction: scene.camera.eye - scene.camera.target,
            };
        }
        scene
    }

    /// Whether the file places a camera (the first one is used unless
    /// [`GltfModel::use_camera`] picks another).
    pub fn has_camera(&self) -> bool {
        self.camera.is_some()
    }

    /// The names of the file's cameras, in node order (unnamed ones are `camera N`).
    pub fn camera_names(&self) -> Vec<&str> {
        self.cameras.iter().map(|(_, _, name)| name.as_str()).collect()
    }

    /// Poses from the file's camera `index` (see [`GltfModel::camera_names`]); false when
    /// there is no such camera.
    pub fn use_camera(&mut self, index: usize) -> bool {
        if index < self.cameras.len() {
            self.camera = Some(index);
            self.scene.camera = self.pose(None, 0.0).camera;
            true
        } else {
            false
        }
    }

    /// The index of the default headlight in the scene's lights, when the file has no
    /// lights and the documented default lighting (headlight and sky) applies.
    pub fn headlight(&self) -> Option<usize> {
        self.headlight
    }

    /// Replaces the camera by [`framing_camera`] on the rest bounds, for an image of
    /// `aspect` (width / height), from `yaw` and `pitch` degrees.
    pub fn frame(&mut self, aspect: f32, yaw: f32, pitch: f32) {
        let (lo, hi) = self.bounds;
        self.camera = None;
        self.scene.camera = framing_camera(lo, hi, aspect, yaw, pitch, UpAxis::Y);
    }

    /// The duration of animation `index` in seconds (0 when there is none).
    pub fn duration(&self, index: usize) -> f32 {
        self.animations.get(index).map_or(0.0, Animation::duration)
    }
}

/// A node's instances under `EXT_mesh_gpu_instancing`, each `T · R · S` from its
/// `TRANSLATION`, `ROTATION` and `SCALE` accessors (each optional, all of one count); one
/// identity for a node without the extension.
fn instance_transforms(
    node: &gltf::Node<'_>,
    accessors: &[gltf::Accessor<'_>],
    buffers: &Buffers<'_>,
    file: &str,
) -> Result<Vec<Mat4>, GltfError> {
    let Some(extension) = node.extension_value("EXT_mesh_gpu_instancing") else {
        return Ok(vec![Mat4::IDENTITY]);
    };
    let invalid = |problem: String| GltfError::Invalid {
        file: file.to_string(),
        object: format!("node {}'s EXT_mesh_gpu_instancing", node.index()),
        problem,
    };
    let accessor = |name: &str| -> Result<Option<&gltf::Accessor<'_>>, GltfError> {
        match extension.get("attributes").and_then(|a| a.get(name)) {
            None => Ok(None),
            Some(v) => {
                let index = v
                    .as_u64()
                    .ok_or_else(|| invalid(format!("attribute {name} is not an accessor index: {v}")))?;
                accessors.get(index as usize).map(Some).ok_or_else(|| {
                    invalid(format!(
                        "attribute {name} names accessor {index}, which the file lacks"
                    ))
                })
            }
        }
    };
    let translations = accessor("TRANSLATION")?
        .map(|a| read_vectors::<3>(a, buffers, "TRANSLATION"))
        .transpose()?;
    let rotations = accessor("ROTATION")?
        .map(|a| read_vectors::<4>(a, buffers, "ROTATION"))
        .transpose()?;
    let scales = accessor("SCALE")?
        .map(|a| read_vectors::<3>(a, buffers, "SCALE"))
        .transpose()?;
    let counts: Vec<usize> = [
        translations.as_ref().map(Vec::len),
        rotations.as_ref().map(Vec::len),
        scales.as_ref().map(Vec::len),
    ]
    .into_iter()
    .flatten()
    .collect();
    let Some(&count) = counts.first() else {
        return Err(invalid("it names none of TRANSLATION, ROTATION and SCALE".into()));
    };
    if counts.iter().any(|&c| c != count) {
        return Err(invalid(format!(
            "its attributes have different counts: {counts:?}"
        )));
    }
    (0..count)
        .map(|k| {
            let t = translations.as_ref().map_or(Vec3::ZERO, |v| Vec3::from(v[k]));
            let r = rotations
                .as_ref()
                .map_or(Quat::IDENTITY, |v| Quat::from_array(v[k]).normalize());
            let s = scales.as_ref().map_or(Vec3::ONE, |v| Vec3::from(v[k]));
            let m = Mat4::from_scale_rotation_translation(s, r, t);
            if m.is_finite() {
                Ok(m)
            } else {
                Err(invalid(format!("instance {k}'s transform is not finite")))
            }
        })
        .collect()
}
