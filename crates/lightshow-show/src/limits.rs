//! What a show file may hold, checked where the file says it: every number finite and of a
//! sane size (at its line and column, before the typed parse turns an `f32` overflow into
//! infinity), and a cap on each kind of table.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::ShowError;
use super::build::Source;
use super::schema::ShowFile;
use lightshow::scene::MAX_LIGHTS;

/// Beyond this magnitude a number is refused: no position, size, intensity or angle in a show
/// is 10¹⁶, and products of two such values still fit in an `f32`.
pub const MAX_MAGNITUDE: f64 = 1e16;

/// The most `[[mesh]]`, `[[material]]`, `[[camera]]` and `[[view]]` tables a show may hold.
pub const MAX_TABLES: usize = 16_384;

/// Checks every number in `text`; a file that does not parse is left to the typed parse,
/// which says where.
pub(super) fn check_numbers(src: &Source<'_>) -> Result<(), ShowError> {
    let Ok(table) = DeTable::parse(src.text) else {
        return Ok(());
    };
    walk_table(table.get_ref(), src)
}

fn walk_table(table: &DeTable<'_>, src: &Source<'_>) -> Result<(), ShowError> {
    table.values().try_for_each(|value| walk(value, src))
}

fn walk(value: &Spanned<DeValue<'_>>, src: &Source<'_>) -> Result<(), ShowError> {
    let number = match value.get_ref() {
        DeValue::Table(t) => return walk_table(t, src),
        DeValue::Array(items) => return items.iter().try_for_each(|v| walk(v, src)),
        DeValue::Float(f) => Some(f.as_str().replace('_', "")),
        DeValue::Integer(i) if i.radix() == 10 => Some(i.as_str().replace('_', "")),
        _ => None,
    };
    let Some(text) = number else { return Ok(()) };
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= MAX_MAGNITUDE => Ok(()),
        Ok(v) if v.is_nan() || v.is_infinite() && text.contains("inf") => Err(src.at(
            value.span(),
            format!("`{text}`: every number in a show must be finite"),
        )),
        _ => Err(src.at(
            value.span(),
            format!("`{text}` is beyond ±{MAX_MAGNITUDE:e}, the largest number a show may give"),
        )),
    }
}

/// Refuses a show with more tables of a kind than lightshow takes, at the first one too many.
pub(super) fn check_counts(parsed: &ShowFile, src: &Source<'_>) -> Result<(), ShowError> {
    let too_many = |what: &str, span: std::ops::Range<usize>, cap: usize| {
        src.at(
            span,
            format!("more than {cap} {what} tables: a show may hold at most {cap}"),
        )
    };
    fn past<T>(tables: &[Spanned<T>], cap: usize) -> Option<std::ops::Range<usize>> {
        tables.get(cap).map(Spanned::span)
    }
    if let Some(span) = past(&parsed.light, MAX_LIGHTS) {
        return Err(too_many("[[light]]", span, MAX_LIGHTS));
    }
    let kinds = [
        ("[[mesh]]", past(&parsed.mesh, MAX_TABLES)),
        ("[[material]]", past(&parsed.material, MAX_TABLES)),
        ("[[camera]]", past(&parsed.camera, MAX_TABLES)),
        ("[[view]]", past(&parsed.view, MAX_TABLES)),
    ];
    for (what, span) in kinds {
        if let Some(span) = span {
            return Err(too_many(what, span, MAX_TABLES));
        }
    }
    Ok(())
}
