#!/usr/bin/env python3
"""Renders, with F3D (a renderer written apart from lightshow), the alpha masks of the animated,
skinned, morphed and transformed Khronos sample models in tests/data/gltf/ at several times
through fixed cameras, and writes them with a manifest (models, times, cameras, F3D's version)
to tests/data/reference-masks/. tests/reference_masks.rs renders the same models, times and
cameras with lightshow and compares the silhouettes. Run by scripts/make-reference-masks.sh.
"""
import json
import pathlib
import struct
import sys
import zlib

import f3d

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "tests/data/gltf"
OUT = ROOT / "tests/data/reference-masks"
WIDTH, HEIGHT = 160, 120

# (name, file): every sample model whose geometry moves (node animation, skins, morph
# targets) or is placed by non-trivial transforms. Left out: MeshPrimitiveModes (points and
# lines, whose rasterisation rules differ between renderers by design).
MODELS = [
    ("AnimatedCube", "AnimatedCube/glTF/AnimatedCube.gltf"),
    ("AnimatedMorphCube", "AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb"),
    ("AnimatedTriangle", "AnimatedTriangle/glTF-Embedded/AnimatedTriangle.gltf"),
    ("BoxAnimated", "BoxAnimated/glTF-Binary/BoxAnimated.glb"),
    ("InterpolationTest", "InterpolationTest/glTF-Binary/InterpolationTest.glb"),
    ("RiggedSimple", "RiggedSimple/glTF-Binary/RiggedSimple.glb"),
    ("SimpleMorph", "SimpleMorph/glTF-Embedded/SimpleMorph.gltf"),
    ("SimpleSkin", "SimpleSkin/glTF-Embedded/SimpleSkin.gltf"),
    ("SimpleSparseAccessor", "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"),
    ("OrientationTest", "OrientationTest/glTF-Binary/OrientationTest.glb"),
]
# Still copies of animated models, their animations removed, so that the rest pose shows the
# mesh's default morph weights (which an animation overrides at every time): (name, source).
STILL = [("SimpleMorphStill", "SimpleMorph/glTF-Embedded/SimpleMorph.gltf")]
# Where in each animation's time range the masks are taken (0: its start).
FRACTIONS = [0.0, 0.37, 0.81]
# The two cameras: F3D's own framing of the rest bounds, then turned 35° about the up axis
# and raised 20°.
TURNS = [("front", 0.0, 0.0), ("oblique", 35.0, 20.0)]


def png_grey(path, width, height, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def still_models():
    """Writes each STILL model (a self-contained .gltf without its animations) beside the
    masks, and returns them as (name, file relative to tests/data/gltf)."""
    models = OUT / "models"
    models.mkdir(parents=True, exist_ok=True)
    out = []
    for name, source in STILL:
        document = json.loads((DATA / source).read_text())
        document.pop("animations", None)
        (models / f"{name}.gltf").write_text(json.dumps(document, indent=1) + "\n")
        out.append((name, f"../reference-masks/models/{name}.gltf"))
    return out


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    f3d.Engine.autoload_plugins()
    entries = []
    for name, file in MODELS + still_models():
        engine = f3d.Engine.create_egl()
        engine.options.update(
            {
                "scene.animation.indices": [0],
                "render.background.color": [0.0, 0.0, 0.0],
            }
        )
        engine.scene.add(str(DATA / file))
        window = engine.window
        window.size = (WIDTH, HEIGHT)
        animation = engine.scene.animation
        animated = animation.count() > 0
        start, end = animation.get_time_range() if animated else (0.0, 0.0)
        camera = window.camera
        camera.reset_to_bounds(0.9)
        base = (tuple(camera.position), tuple(camera.focal_point), tuple(camera.view_up), camera.view_angle)
        for label, azimuth, elevation in TURNS:
            camera.position, camera.focal_point, camera.view_up = base[0], base[1], base[2]
            camera.view_angle = base[3]
            camera.azimuth(azimuth)
            camera.elevation(elevation)
            eye, target, up, fov = tuple(camera.position), tuple(camera.focal_point), tuple(camera.view_up), camera.view_angle
            for fraction in FRACTIONS if animated else [0.0]:
                time = start + fraction * (end - start)
                if animated:
                    animation.load_time(time)
                camera.position, camera.focal_point, camera.view_up, camera.view_angle = eye, target, up, fov
                image = window.render_to_image(True)
                assert (image.width, image.height, image.channel_count) == (WIDTH, HEIGHT, 4)
                content = image.content
                # F3D's image is bottom-up, as OpenGL reads it; the PNG is top-down.
                rows = []
                for y in range(HEIGHT - 1, -1, -1):
                    row = content[4 * WIDTH * y : 4 * WIDTH * (y + 1)]
                    rows.append([255 if row[4 * x + 3] > 0 else 0 for x in range(WIDTH)])
                mask = f"{name}_{label}_{fraction:.2f}.png"
                png_grey(OUT / mask, WIDTH, HEIGHT, rows)
                entries.append(
                    {
                        "model": file,
                        "mask": mask,
                        "animation": 0 if animated else None,
                        "time": time,
                        "eye": list(eye),
                        "target": list(target),
                        "up": list(up),
                        "fov_degrees": fov,
                    }
                )
                print(f"{mask}: {sum(map(sum, rows)) // 255} covered pixels", file=sys.stderr)
    manifest = {
        "renderer": f"F3D {f3d.Engine.get_lib_info().version}",
        "size": [WIDTH, HEIGHT],
        "entries": entries,
    }
    (OUT / "manifest.json").write_text(json.dumps(manifest, indent=1) + "\n")


if __name__ == "__main__":
    main()
