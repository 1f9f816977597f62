"""Writes examples/shows/textures/window-light-map.png: sunlight through a four-pane window
falling on the rug (the chapter's light map: a precomputed lighting texture that modulates
the base texture through the second UV set). Dim room light around a bright, slanted patch
crossed by the window's bars, with soft edges. Standard library only."""

import math
import pathlib
import struct
import zlib

SIZE = 128
DIM, BRIGHT = 0.1, 1.0


def light(u, v):
    # The patch: a parallelogram slanted by the sun's angle, its edges softened over ~3 texels.
    x, y = u - 0.35 * (v - 0.5), v
    inside = lambda t, lo, hi: min(1.0, max(0.0, min(t - lo, hi - t) * SIZE / 3.0))
    patch = inside(x, 0.22, 0.78) * inside(y, 0.18, 0.82)
    bars = 1.0 - 0.75 * max(1.0 - abs(x - 0.5) * SIZE / 2.5, 1.0 - abs(y - 0.5) * SIZE / 2.5, 0.0)
    return DIM + (BRIGHT - DIM) * patch * bars


rows = b""
for j in range(SIZE):
    row = bytearray([0])
    for i in range(SIZE):
        value = light((i + 0.5) / SIZE, (j + 0.5) / SIZE)
        # sRGB-encoded like the other colour textures (light maps are colour data here).
        c = value * 12.92 if value <= 0.0031308 else 1.055 * value ** (1 / 2.4) - 0.055
        row += bytes([round(255 * c)] * 3)
    rows += bytes(row)


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", SIZE, SIZE, 8, 2, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")
out = pathlib.Path(__file__).resolve().parent.parent / "examples/shows/textures/window-light-map.png"
out.write_bytes(png)
print(f"wrote {out} ({SIZE}x{SIZE})")
