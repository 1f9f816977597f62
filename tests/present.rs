//! Presenting to a window (the `window` feature): the viewer example, run in this process on
//! the main thread (winit needs it: this test has no harness), presents 30 frames of the
//! showcase with validation and synchronization validation on, asks for a smaller window
//! after 10, and must see the swapchain recreated at the new size and no validation message.
//! Needs an X server: CI runs it under `xvfb-run`.

#[path = "../examples/viewer.rs"]
mod viewer;

fn main() {
    let outcome = viewer::run(viewer::Args {
        scene: None,
        frames: Some(30),
        resize_at: Some(10),
        validate: true,
    })
    .unwrap_or_else(|e| panic!("present: the viewer failed: {e}"));
    assert_eq!(outcome.frames, 30, "present: frames presented");
    assert_eq!(
        outcome.recreations, 1,
        "present: the resize recreates the swapchain once"
    );
    assert_eq!(
        outcome.extent,
        (720, 405),
        "present: the swapchain follows the window's new size"
    );
    assert_eq!(outcome.messages, 0);
    println!("present_30_frames_resized_once ... ok");
}
