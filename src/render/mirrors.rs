//! Planning a frame's mirrors: the reflected views it draws, depth first, and the order of
//! the stencil steps that nest them. Pure CPU; [`super::passes::mirror`] turns the steps
//! into passes.
//!
//! A view at level L (the camera's is level 0) draws where the stencil holds L. For each
//! mirror it sees from the front whose outline lands on screen: **enter** marks the mirror
//! (stencil L → L+1 where its outline passes the depth test), pushes depth to the far plane
//! there, and draws the scene through the reflected view at level L+1 (the view matrix times
//! the mirror matrix, the reflected eye, the winding flipped, clipped to the mirror's plane,
//! scissored to the mirror's bounds), then its own mirrors, recursively; **leave** multiplies
//! the mirror's tint into the reflection, restores the mirror's depth and returns the stencil
//! to L. At the last level, or once the frame's cap on reflected views is reached, mirrors
//! are drawn **opaque** in their tint. With k mirrors that see each other, a depth of N draws
//! about k·(k−1)^(N−1) reflected views.

use glam::{Mat4, Vec3, Vec4};

use super::view::{View, Viewport};
use crate::gpu::StencilState;
use crate::reference::mirror::{mirror_matrix_of_plane, oblique_projection};
use crate::scene::{MAX_MIRROR_DEPTH, Mirror, Reflections};

/// How reflected views keep out what lies behind their mirror.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MirrorClipping {
    /// A clip distance where the device has `shaderClipDistance`, else the oblique near plane.
    #[default]
    Auto,
    /// Lengyel's oblique near plane, whatever the device has (for checking it).
    ObliqueNearPlane,
}

/// One reflected view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReflectedView {
    /// Index into the scene's mirrors.
    pub mirror: usize,
    /// Its level (1: seen directly in a mirror); the stencil holds it inside the mirror.
    pub level: u32,
    /// The view the mirror is seen in (index into the frame's views).
    pub parent: u32,
    /// The reflected view (index into the frame's views).
    pub view: u32,
    /// The mirror's bounds on screen in the parent view (and within the parent's).
    pub scissor: Viewport,
}

/// One step of a frame's mirror passes, in order.
#[derive(Debug, Clone, PartialEq)]
pub enum MirrorStep {
    /// Mark the mirror, reset depth behind it, draw the reflected view.
    Enter(ReflectedView),
    /// Tint the reflection, restore the mirror's depth and the stencil.
    Leave(ReflectedView),
    /// Draw these mirrors opaque, in their tint, in view `view` at stencil `level`.
    Opaque {
        /// Index into the frame's views.
        view: u32,
        /// The stencil value of that view.
        level: u32,
        /// Indices into the scene's mirrors.
        mirrors: Vec<usize>,
        /// Their bounds on screen, for the scissor.
        scissor: Viewport,
    },
}

/// The mirror work of one camera view.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MirrorPlan {
    /// The reflected views, to be added to the frame's views after the ones before them.
    pub views: Vec<View>,
    /// The steps, in the order their passes run.
    pub steps: Vec<MirrorStep>,
    /// Whether the depth was clamped to [`MAX_MIRROR_DEPTH`].
    pub depth_clamped: bool,
}

/// What the planner needs to know.
#[derive(Debug, Clone, Copy)]
pub struct MirrorContext<'a> {
    /// The scene's mirrors.
    pub mirrors: &'a [Mirror],
    /// How deep they recurse.
    pub reflections: Reflections,
    /// The target's size, for views without a viewport.
    pub target: (u32, u32),
    /// Whether reflected views may use a clip distance (the device has it, and the plan
    /// asks for it).
    pub clip_distance: bool,
}

/// Plans the mirrors seen from `camera`, frame view `camera_index`, with reflected views
/// numbered from `first_index`.
pub fn plan_mirrors(
    cx: &MirrorContext<'_>,
    camera: &View,
    camera_index: u32,
    first_index: u32,
) -> MirrorPlan {
    let depth = cx.reflections.depth.min(MAX_MIRROR_DEPTH);
    let mut plan = MirrorPlan {
        depth_clamped: cx.reflections.depth > MAX_MIRROR_DEPTH,
        ..MirrorPlan::default()
    };
    let full = camera.viewport.unwrap_or(Viewport {
        x: 0,
        y: 0,
        width: cx.target.0,
        height: cx.target.1,
    });
    let scissor = camera.scissor.unwrap_or(full);
    let mut planner = Planner {
        cx,
        depth,
        first_index,
        plan: &mut plan,
    };
    planner.visit(camera, camera_index, 0, scissor, full, None);
    plan
}

struct Planner<'a, 'p> {
    cx: &'a MirrorContext<'a>,
    depth: u32,
    first_index: u32,
    plan: &'p mut MirrorPlan,
}

impl Planner<'_, '_> {
    fn visit(
        &mut self,
        view: &View,
        index: u32,
        level: u32,
        scissor: Viewport,
        viewport: Viewport,
        through: Option<usize>,
    ) {
        let mut opaque: Vec<usize> = Vec::new();
        let mut opaque_bounds: Option<Viewport> = None;
        for (m, mirror) in self.cx.mirrors.iter().enumerate() {
            if Some(m) == through || !faces(mirror, view.eye) {
                continue;
            }
            let Some(bounds) = screen_bounds(mirror, view, viewport, scissor) else {
                continue;
            };
            let capped = self.plan.views.len() >= self.cx.reflections.max_views;
            let reflected = if level < self.depth && !capped {
                reflected_view(view, mirror, level + 1, bounds, self.cx)
            } else {
                None
            };
            let Some(child) = reflected else {
                opaque.push(m);
                opaque_bounds = Some(opaque_bounds.map_or(bounds, |b| union(b, bounds)));
                continue;
            };
            let node = ReflectedView {
                mirror: m,
                level: level + 1,
                parent: index,
                view: self.first_index + self.plan.views.len() as u32,
                scissor: bounds,
            };
            self.plan.views.push(child);
            self.plan.steps.push(MirrorStep::Enter(node));
            self.visit(&child, node.view, level + 1, bounds, viewport, Some(m));
            self.plan.steps.push(MirrorStep::Leave(node));
        }
        if let Some(scissor) = opaque_bounds {
            self.plan.steps.push(MirrorStep::Opaque {
                view: index,
                level,
                mirrors: opaque,
                scissor,
            });
        }
    }
}

/// Whether `eye` is on the reflecting side of `mirror`.
fn faces(mirror: &Mirror, eye: Vec3) -> bool {
    mirror.plane().dot(eye.extend(1.0)) > 1e-5
}

fn union(a: Viewport, b: Viewport) -> Viewport {
    let x0 = a.x.min(b.x);
    let y0 = a.y.min(b.y);
    let x1 = (a.x + a.width).max(b.x + b.width);
    let y1 = (a.y + a.height).max(b.y + b.height);
    Viewport {
        x: x0,
        y: y0,
        width: x1 - x0,
        height: y1 - y0,
    }
}

/// The pixels `mirror`'s outline covers in `view` (drawn into `viewport`), grown by a pixel
/// and kept within `within`; `None` when it is off screen or behind the eye.
pub fn screen_bounds(mirror: &Mirror, view: &View, viewport: Viewport, within: Viewport) -> Option<Viewport> {
    let vp = view.view_projection();
    let clip: Vec<Vec4> = mirror.outline.iter().map(|p| vp * p.extend(1.0)).collect();
    // Sutherland–Hodgman against Vulkan's near plane, z ≥ 0 (w > 0 there).
    let mut kept = Vec::new();
    for (i, &a) in clip.iter().enumerate() {
        let b = clip[(i + 1) % clip.len()];
        if a.z >= 0.0 {
            kept.push(a);
        }
        if (a.z >= 0.0) != (b.z >= 0.0) {
            let t = a.z / (a.z - b.z);
            kept.push(a + (b - a) * t);
        }
    }
    let points: Vec<(f32, f32)> = kept
        .iter()
        .filter(|c| c.w > 1e-6)
        .map(|c| {
            (
                viewport.x as f32 + (c.x / c.w + 1.0) / 2.0 * viewport.width as f32,
                viewport.y as f32 + (c.y / c.w + 1.0) / 2.0 * viewport.height as f32,
            )
        })
        .collect();
    if points.is_empty() {
        return None;
    }
    let (mut x0, mut y0, mut x1, mut y1) =
        (f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY);
    for (x, y) in points {
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    }
    let lo_x = (x0.floor() - 1.0).max(within.x as f32);
    let lo_y = (y0.floor() - 1.0).max(within.y as f32);
    let hi_x = (x1.ceil() + 1.0).min((within.x + within.width) as f32);
    let hi_y = (y1.ceil() + 1.0).min((within.y + within.height) as f32);
    if hi_x <= lo_x || hi_y <= lo_y {
        return None;
    }
    Some(Viewport {
        x: lo_x as u32,
        y: lo_y as u32,
        width: (hi_x - lo_x) as u32,
        height: (hi_y - lo_y) as u32,
    })
}

/// `parent` reflected in `mirror`, drawn at stencil `level` within `scissor`; `None` when
/// only an oblique near plane can clip and it degenerates (the eye nearly on the plane, so
/// the mirror is seen edge on).
pub fn reflected_view(
    parent: &View,
    mirror: &Mirror,
    level: u32,
    scissor: Viewport,
    cx: &MirrorContext<'_>,
) -> Option<View> {
    let plane = mirror.plane();
    let m = mirror_matrix_of_plane(plane);
    let view = parent.view * m;
    let (projection, clip_plane) = if cx.clip_distance {
        (parent.projection, Some(plane))
    } else {
        // The plane in the reflected view's space: planes transform by the inverse transpose.
        let in_view = view.inverse().transpose() * plane;
        (oblique_projection(parent.projection, in_view)?, None)
    };
    Some(View {
        view,
        projection,
        eye: m.transform_point3(parent.eye),
        clip_plane,
        front_face: parent.front_face.flipped(),
        stencil: Some(StencilState::equal(level)),
        viewport: parent.viewport,
        scissor: Some(scissor),
        cheap_shading: cx.reflections.cheap_shading,
        skip_environment_users: parent.skip_environment_users,
    })
}

/// The mirror matrix of `mirror`'s plane (what a reflected view appends to its parent's).
pub fn mirror_matrix_of(mirror: &Mirror) -> Mat4 {
    mirror_matrix_of_plane(mirror.plane())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Camera;

    /// Two mirrors facing each other across z = ±2, and a camera between them looking at
    /// the far one at a slant.
    fn facing(depth: u32) -> (Vec<Mirror>, View, Reflections) {
        let a = Mirror::rectangle("a", Vec3::new(0.0, 1.0, -2.0), Vec3::X * 1.5, Vec3::Y);
        let b = Mirror::rectangle("b", Vec3::new(0.0, 1.0, 2.0), -Vec3::X * 1.5, Vec3::Y);
        let camera = Camera {
            eye: Vec3::new(0.3, 1.0, 0.5),
            target: Vec3::new(0.0, 1.0, -2.0),
            up: Vec3::Y,
            fov_y: 1.0,
            near: 0.05,
            far: 100.0,
            orthographic: None,
        };
        let reflections = Reflections {
            depth,
            ..Reflections::default()
        };
        (vec![a, b], View::of_camera(&camera, 64, 48), reflections)
    }

    fn plan(depth: u32, clip_distance: bool) -> MirrorPlan {
        let (mirrors, camera, reflections) = facing(depth);
        let cx = MirrorContext {
            mirrors: &mirrors,
            reflections,
            target: (64, 48),
            clip_distance,
        };
        plan_mirrors(&cx, &camera, 0, 1)
    }

    #[test]
    fn facing_mirrors_nest_one_view_per_level() {
        for depth in 0..5 {
            let p = plan(depth, true);
            assert_eq!(
                p.views.len() as u32,
                depth,
                "the camera sees one mirror; each level sees the other"
            );
            let enters = p
                .steps
                .iter()
                .filter(|s| matches!(s, MirrorStep::Enter(_)))
                .count();
            let leaves = p
                .steps
                .iter()
                .filter(|s| matches!(s, MirrorStep::Leave(_)))
                .count();
            assert_eq!((enters, leaves), (depth as usize, depth as usize));
            let Some(MirrorStep::Opaque { level, .. }) =
                p.steps.iter().find(|s| matches!(s, MirrorStep::Opaque { .. }))
            else {
                panic!("the last level draws its mirror opaque")
            };
            assert_eq!(*level, depth);
            // Levels alternate between the two mirrors and nest: enter 1, enter 2, ...
            for (k, step) in p.steps.iter().take(depth as usize).enumerate() {
                let MirrorStep::Enter(node) = step else {
                    panic!("enters first")
                };
                assert_eq!(
                    (node.level, node.mirror, node.view),
                    (k as u32 + 1, k % 2, k as u32 + 1)
                );
            }
        }
    }

    #[test]
    fn reflected_views_flip_the_winding_and_reflect_the_eye() {
        let p = plan(2, true);
        let (mirrors, camera, _) = facing(2);
        let first = p.views[0];
        assert_eq!(first.front_face, camera.front_face.flipped());
        assert_eq!(
            p.views[1].front_face, camera.front_face,
            "two reflections restore it"
        );
        assert!((first.eye - Vec3::new(0.3, 1.0, -4.5)).length() < 1e-5);
        assert_eq!(first.clip_plane, Some(mirrors[0].plane()));
        assert_eq!(first.stencil, Some(StencilState::equal(1)));
        // The eye of the view matrix is the reflected eye.
        let eye = first.view.inverse().transform_point3(Vec3::ZERO);
        assert!((eye - first.eye).length() < 1e-4);
    }

    #[test]
    fn mirrors_seen_from_behind_or_off_screen_are_skipped() {
        let (mut mirrors, camera, reflections) = facing(3);
        mirrors.push(Mirror::rectangle(
            "behind the camera",
            Vec3::new(0.0, 1.0, 1.5),
            Vec3::X,
            Vec3::Y,
        ));
        mirrors.push(Mirror::rectangle(
            "far off to the side",
            Vec3::new(40.0, 1.0, -2.0),
            Vec3::X,
            Vec3::Y,
        ));
        let cx = MirrorContext {
            mirrors: &mirrors,
            reflections,
            target: (64, 48),
            clip_distance: true,
        };
        let p = plan_mirrors(&cx, &camera, 0, 1);
        let entered: Vec<usize> = p
            .steps
            .iter()
            .filter_map(|s| {
                if let MirrorStep::Enter(n) = s {
                    Some(n.mirror)
                } else {
                    None
                }
            })
            .collect();
        assert!(!entered.contains(&3), "off screen");
        assert_eq!(entered.first(), Some(&0));
    }

    #[test]
    fn the_view_cap_stops_recursion() {
        let (mirrors, camera, mut reflections) = facing(6);
        reflections.max_views = 3;
        let cx = MirrorContext {
            mirrors: &mirrors,
            reflections,
            target: (64, 48),
            clip_distance: true,
        };
        let p = plan_mirrors(&cx, &camera, 0, 1);
        assert_eq!(p.views.len(), 3);
        let deeper = plan(MAX_MIRROR_DEPTH + 3, true);
        assert!(deeper.depth_clamped);
        assert_eq!(deeper.views.len() as u32, MAX_MIRROR_DEPTH);
    }

    #[test]
    fn oblique_clipping_replaces_the_clip_plane() {
        let p = plan(1, false);
        let view = p.views[0];
        assert_eq!(view.clip_plane, None);
        let (mirrors, camera, _) = facing(1);
        // A point just in front of mirror a (the room side) is kept, one behind it clipped.
        let depth = |x: Vec3| {
            let c = view.view_projection() * x.extend(1.0);
            c.z / c.w
        };
        assert!(depth(Vec3::new(0.0, 1.0, -1.5)) > 0.0);
        assert!(depth(Vec3::new(0.0, 1.0, -2.5)) < 0.0);
        assert_ne!(view.projection, camera.projection);
        let _ = mirrors;
    }
}
