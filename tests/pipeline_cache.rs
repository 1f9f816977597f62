//! The pipeline cache file survives anything: a missing file is created, and a corrupt,
//! truncated or foreign one is ignored (a warning, never an error) and replaced by a valid
//! one when the context drops; the next context starts from it.

use lightshow::gpu::pipeline_cache::{check_file, wrap};
use lightshow::gpu::{ContextOptions, GpuContext};
use lightshow::render::{FramePlan, OffscreenTarget, SceneRenderer};

fn render_once(dir: &std::path::Path) -> (std::path::PathBuf, lightshow::gpu::pipeline_cache::CacheIdentity) {
    let ctx = GpuContext::new(&ContextOptions {
        pipeline_cache_dir: Some(dir.to_path_buf()),
        ..ContextOptions::validated()
    })
    .expect("a context, whatever the cache file holds");
    let scene = lightshow::showcase::default_scene();
    let target = OffscreenTarget::new(&ctx, 32, 24).unwrap();
    let mut renderer = SceneRenderer::new(&ctx, &scene).unwrap();
    let mut slot = renderer.new_slot(&ctx, target).unwrap();
    renderer
        .render(&ctx, &scene, &FramePlan::camera(), &mut slot)
        .unwrap();
    let path = ctx.pipeline_cache_path().expect("a cache file").to_path_buf();
    let identity = ctx.pipeline_cache_identity();
    let canary = ctx.canary();
    drop((renderer, slot));
    drop(ctx);
    assert_eq!(canary.count(), 0, "{:#?}", canary.messages());
    (path, identity)
}

#[test]
fn pipeline_cache_files_are_made_and_bad_ones_replaced() {
    let dir = std::env::temp_dir().join(format!("lightshow-pipeline-cache-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (path, identity) = render_once(&dir);
    let first = std::fs::read(&path).expect("the cache is written when the context drops");
    let data = check_file(&first, &identity).expect("a valid cache file");
    assert!(data.len() >= 32, "the driver's data with its header");

    let mut flipped = first.clone();
    let middle = flipped.len() / 2;
    flipped[middle] ^= 0x5a;
    let mut foreign = data.clone();
    foreign[16] ^= 0xff; // another pipelineCacheUUID
    let bad: [(&str, Vec<u8>); 4] = [
        ("garbage", b"not a pipeline cache at all".to_vec()),
        ("truncated", first[..first.len() / 2].to_vec()),
        ("corrupt", flipped),
        ("foreign", wrap(&foreign)),
    ];
    for (what, bytes) in bad {
        std::fs::write(&path, &bytes).unwrap();
        assert!(check_file(&bytes, &identity).is_err(), "{what} passes the check");
        let (again, _) = render_once(&dir);
        assert_eq!(again, path);
        let rewritten = std::fs::read(&path).unwrap();
        check_file(&rewritten, &identity)
            .unwrap_or_else(|e| panic!("after a {what} file the cache is not valid again: {e}"));
    }
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "only the cache file, no temporaries: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
