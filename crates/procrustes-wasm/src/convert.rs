//! Conversions at the boundary: flat arrays to point triples, names to models, errors to
//! `JsError`s that carry a machine-readable code and details.
//!
//! Nothing here formats a float as text: floats cross as `"f64:<16 hex digits of the bits>"`,
//! exact and cheap, and the TypeScript side writes every message from its catalogues. That keeps
//! Rust's float formatting (and the core's English `Display` texts) out of the wasm.

use procrustes::{Axis, Error, Frame, Model, Warning};
use wasm_bindgen::JsError;

/// Views a flat x, y, z array as points.
pub(crate) fn triples<'a>(flat: &'a [f64], frame: &str) -> Result<&'a [[f64; 3]], JsError> {
    let (points, rest) = flat.as_chunks::<3>();
    if rest.is_empty() {
        Ok(points)
    } else {
        Err(shape_error(frame, 3))
    }
}

pub(crate) fn shape_error(what: &str, per_item: usize) -> JsError {
    JsError::new(&format!(
        "shape\t{{\"what\":\"{what}\",\"per\":{per_item}}}"
    ))
}

pub(crate) fn model(kind: &str, fixed_scale: f64) -> Result<Model, JsError> {
    let model = match kind {
        "similarity" => Model::Similarity,
        "rigid" => Model::Rigid,
        "fixed_scale" => Model::FixedScale(fixed_scale),
        other => {
            return Err(JsError::new(&format!(
                "model\t{{\"model\":{}}}",
                json_string(other)
            )))
        }
    };
    model.validate().map_err(|e| error(&e))?;
    Ok(model)
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A float for the details: its bits as `"f64:…"`, or null for NaN and infinities.
pub(crate) fn json_number(x: f64) -> String {
    if x.is_finite() {
        format!("\"f64:{:016x}\"", x.to_bits())
    } else {
        "null".into()
    }
}

fn frame(f: Frame) -> &'static str {
    match f {
        Frame::A => "\"A\"",
        Frame::B => "\"B\"",
    }
}

fn axis(a: Axis) -> &'static str {
    match a {
        Axis::X => "\"x\"",
        Axis::Y => "\"y\"",
        Axis::Z => "\"z\"",
    }
}

/// Code and details (a JSON object) of an error. Point indices stay 0-based.
fn error_parts(e: &Error) -> (&'static str, String) {
    match e {
        Error::TooFewPoints { found } => ("too_few_points", format!("{{\"found\":{found}}}")),
        Error::TooFewUsedPoints { used } => ("too_few_used_points", format!("{{\"used\":{used}}}")),
        Error::LengthMismatch { a, b } => ("length_mismatch", format!("{{\"a\":{a},\"b\":{b}}}")),
        Error::WeightCountMismatch { weights, points } => (
            "weight_count_mismatch",
            format!("{{\"weights\":{weights},\"points\":{points}}}"),
        ),
        Error::NonFinite {
            frame: f,
            point,
            axis: x,
        } => (
            "non_finite",
            format!(
                "{{\"frame\":{},\"point\":{point},\"axis\":{}}}",
                frame(*f),
                axis(*x)
            ),
        ),
        Error::InvalidWeight { point, weight } => (
            "invalid_weight",
            format!("{{\"point\":{point},\"weight\":{}}}", json_number(*weight)),
        ),
        Error::AllWeightsZero => ("all_weights_zero", "{}".into()),
        Error::InvalidScale { scale } => (
            "invalid_scale",
            format!("{{\"scale\":{}}}", json_number(*scale)),
        ),
        Error::Coincident { frame: f, point } => (
            "coincident",
            format!("{{\"frame\":{},\"point\":{point}}}", frame(*f)),
        ),
        Error::Collinear {
            frame: f,
            used,
            ratio,
        } => (
            "collinear",
            format!(
                "{{\"frame\":{},\"used\":{used},\"ratio\":{}}}",
                frame(*f),
                json_number(*ratio)
            ),
        ),
        Error::IndeterminateRotation => ("indeterminate_rotation", "{}".into()),
        Error::Numerical { what } => ("numerical", format!("{{\"what\":{}}}", json_string(what))),
        Error::InvalidNominalLength { length } => (
            "invalid_nominal_length",
            format!("{{\"length\":{}}}", json_number(*length)),
        ),
        Error::NonFiniteBarEnd { bar } => ("non_finite_bar_end", format!("{{\"bar\":{bar}}}")),
        Error::NoBars => ("no_bars", "{}".into()),
        Error::NoPoints => ("no_points", "{}".into()),
        Error::Overflow => ("overflow", "{}".into()),
        _ => ("other", "{}".into()),
    }
}

pub(crate) fn error(e: &Error) -> JsError {
    let (code, details) = error_parts(e);
    JsError::new(&format!("{code}\t{details}"))
}

/// A warning as a JSON object: `code` and the figures it carries.
pub(crate) fn warning_json(w: &Warning) -> String {
    let fields = match w {
        Warning::Reflection { ratio } => {
            format!("\"code\":\"reflection\",\"ratio\":{}", json_number(*ratio))
        }
        Warning::WeakGeometry {
            frame: f,
            conditioning,
        } => format!(
            "\"code\":\"weak_geometry\",\"frame\":{},\"conditioning\":{}",
            frame(*f),
            json_number(*conditioning)
        ),
        Warning::SmallSpread { frame: f, ratio } => format!(
            "\"code\":\"small_spread\",\"frame\":{},\"ratio\":{}",
            frame(*f),
            json_number(*ratio)
        ),
        Warning::GimbalLock => "\"code\":\"gimbal_lock\"".into(),
        Warning::LargeScale { ppm } => {
            format!("\"code\":\"large_scale\",\"ppm\":{}", json_number(*ppm))
        }
        Warning::DuplicatePoint {
            frame: f,
            first,
            second,
        } => format!(
            "\"code\":\"duplicate_point\",\"frame\":{},\"first\":{first},\"second\":{second}",
            frame(*f)
        ),
        Warning::DiagnosticsSkipped { points, limit } => {
            format!("\"code\":\"diagnostics_skipped\",\"points\":{points},\"limit\":{limit}")
        }
        _ => "\"code\":\"other\"".into(),
    };
    format!("{{{fields}}}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_escapes_and_numbers() {
        assert_eq!(json_string("a\"b\\c\n"), "\"a\\\"b\\\\c\\u000a\"");
        assert_eq!(json_number(1.0), "\"f64:3ff0000000000000\"");
        assert_eq!(json_number(f64::NAN), "null");
        assert_eq!(json_number(-2.5), "\"f64:c004000000000000\"");
    }

    #[test]
    fn error_parts_keep_indices_zero_based() {
        let (code, details) = error_parts(&Error::NonFinite {
            frame: Frame::B,
            point: 7,
            axis: Axis::Y,
        });
        assert_eq!(code, "non_finite");
        assert_eq!(details, "{\"frame\":\"B\",\"point\":7,\"axis\":\"y\"}");
    }

    #[test]
    fn warnings_carry_code_and_figures() {
        let w = warning_json(&Warning::DuplicatePoint {
            frame: Frame::A,
            first: 0,
            second: 4,
        });
        assert_eq!(
            w,
            "{\"code\":\"duplicate_point\",\"frame\":\"A\",\"first\":0,\"second\":4}"
        );
        let r = warning_json(&Warning::LargeScale { ppm: 1.0 });
        assert_eq!(
            r,
            "{\"code\":\"large_scale\",\"ppm\":\"f64:3ff0000000000000\"}"
        );
    }
}
