//! Tiles PNG images into one contact sheet, in the order given, 4 to a row:
//!
//! ```text
//! cargo run --example contact_sheet -- OUT.png A.png B.png ...
//! ```
//!
//! `scripts/contact-sheet.sh` renders every example show and makes `docs/example-shows.png`
//! with it.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = args.next().ok_or("usage: contact_sheet OUT.png IMAGE.png...")?;
    let images = args
        .map(|p| {
            image::open(&p)
                .map(|i| i.to_rgba8())
                .map_err(|e| format!("{p}: {e}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let first = images.first().ok_or("no image to tile")?;
    let (w, h) = first.dimensions();
    const COLUMNS: u32 = 4;
    const GAP: u32 = 4;
    let rows = (images.len() as u32).div_ceil(COLUMNS);
    let mut sheet = image::RgbaImage::from_pixel(
        COLUMNS * (w + GAP) + GAP,
        rows * (h + GAP) + GAP,
        image::Rgba([255, 255, 255, 255]),
    );
    for (i, tile) in images.iter().enumerate() {
        if tile.dimensions() != (w, h) {
            return Err(format!("image {} is {:?}, the first {w}x{h}", i + 1, tile.dimensions()).into());
        }
        let (col, row) = (i as u32 % COLUMNS, i as u32 / COLUMNS);
        image::imageops::replace(
            &mut sheet,
            tile,
            i64::from(GAP + col * (w + GAP)),
            i64::from(GAP + row * (h + GAP)),
        );
    }
    lightshow::output::write_png_atomic(std::path::Path::new(&out), &sheet)?;
    println!("{out}: {} images, {} rows", images.len(), rows);
    Ok(())
}
