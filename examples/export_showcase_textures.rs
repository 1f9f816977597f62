//! Writes the built-in showcase's textures (and the brick height map its normal map is built
//! from) as PNG files, for `examples/shows/showcase.toml`, which describes the showcase as a
//! show file: `cargo run --example export_showcase_textures -- examples/shows/textures`.

fn main() -> lightshow::Result<()> {
    let dir = std::path::PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "examples/shows/textures".into()),
    );
    std::fs::create_dir_all(&dir).map_err(|source| lightshow::Error::Io {
        path: dir.clone(),
        source,
    })?;
    let scene = lightshow::showcase::default_scene();
    for texture in &scene.textures {
        let name = texture.name.replace(' ', "-");
        if name == "brick-normals" {
            continue; // built from the height map when the show loads
        }
        let path = dir.join(format!("{name}.png"));
        lightshow::output::write_png_atomic(&path, &texture.pixels.to_rgba8())?;
        println!("wrote {}", path.display());
    }
    let path = dir.join("brick-heights.png");
    lightshow::output::write_png_atomic(&path, &lightshow::showcase::brick_heights())?;
    println!("wrote {}", path.display());
    Ok(())
}
