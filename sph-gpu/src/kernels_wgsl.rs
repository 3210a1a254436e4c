//! Smoothing kernels emitted as WGSL with the same shapes and constants as
//! `sph_core::kernels` (written as sigma_D / h^D f(r/h), the powers of h
//! formed in f64 on the host).

use crate::sdf_wgsl::lit;
use sph_core::constants::{CUBIC_SPLINE, Normalisation, POLY6, SPIKY, VISCOSITY, WENDLAND_C2};
use sph_core::kernels::KernelKind;
use std::fmt::Write;

fn sigma(kind: KernelKind) -> Normalisation {
    match kind {
        KernelKind::Spiky => SPIKY,
        KernelKind::Poly6 => POLY6,
        KernelKind::Viscosity => VISCOSITY,
        KernelKind::CubicSpline => CUBIC_SPLINE,
        KernelKind::WendlandC2 => WENDLAND_C2,
    }
}

/// WGSL `fn {name}_w(r)`, `fn {name}_gf(r)` (= (1/r) dW/dr) and, where the
/// kernel has one, `fn {name}_lap(r)`, for support `h`.
pub fn emit<const D: usize>(name: &str, kind: KernelKind, h: f64) -> String {
    let s = sigma(kind).for_dim::<D>();
    let hd = h.powi(D as i32);
    let (w, l) = (lit(s / hd), lit(s / (hd * h * h)));
    let dm1 = lit(D as f64 - 1.0);
    let d = lit(D as f64);
    let (h_lit, inv_h) = (lit(h), lit(1.0 / h));
    let head = format!("let q = r * {inv_h};\n  if (r >= {h_lit} || q >= 1.0) {{ return 0.0; }}\n");
    let (wf, gf, lap) = match kind {
        KernelKind::Spiky => (
            format!("let a = 1.0 - q; return {w} * a * a * a;"),
            format!(
                "if (q <= 0.0) {{ return 0.0; }} let a = 1.0 - q; return -3.0 * {l} * a * a / q;"
            ),
            None,
        ),
        KernelKind::Poly6 => (
            format!("let a = 1.0 - q * q; return {w} * a * a * a;"),
            format!("let a = 1.0 - q * q; return -6.0 * {l} * a * a;"),
            Some(format!(
                "let a = 1.0 - q * q; return {l} * (-6.0 * {d} * a * a + 24.0 * q * q * a);"
            )),
        ),
        KernelKind::Viscosity => (
            // Held at the CPU's floor q = 1e-6 near the singular centre.
            if D == 2 {
                format!(
                    "let z = max(q, 1e-6); return {w} * max(z * z / 4.0 - z * z * z / 9.0 - 5.0 / 36.0 - log(z) / 6.0, 0.0);"
                )
            } else {
                format!(
                    "let z = max(q, 1e-6); return {w} * max(-z * z * z / 2.0 + z * z + 1.0 / (2.0 * z) - 1.0, 0.0);"
                )
            },
            if D == 2 {
                format!(
                    "if (q <= 0.0) {{ return 0.0; }} let z = max(q, 1e-6); return {l} * min(z / 2.0 - z * z / 3.0 - 1.0 / (6.0 * z), 0.0) / q;"
                )
            } else {
                format!(
                    "if (q <= 0.0) {{ return 0.0; }} let z = max(q, 1e-6); return {l} * min(-1.5 * z * z + 2.0 * z - 1.0 / (2.0 * z * z), 0.0) / q;"
                )
            },
            Some(format!(
                "return {l} * {} * (1.0 - q);",
                if D == 2 { "1.0" } else { "6.0" }
            )),
        ),
        KernelKind::CubicSpline => (
            format!(
                "if (q <= 0.5) {{ return {w} * (6.0 * (q * q * q - q * q) + 1.0); }} let a = 1.0 - q; return {w} * 2.0 * a * a * a;"
            ),
            format!(
                "if (q <= 0.5) {{ return {l} * 6.0 * (3.0 * q - 2.0); }} let a = 1.0 - q; return -{l} * 6.0 * a * a / q;"
            ),
            Some(format!(
                "if (q <= 0.5) {{ return {l} * (36.0 * q - 12.0 + {dm1} * (18.0 * q - 12.0)); }} let a = 1.0 - q; return {l} * (12.0 * a - {dm1} * 6.0 * a * a / q);"
            )),
        ),
        KernelKind::WendlandC2 => (
            format!("let a = 1.0 - q; let a2 = a * a; return {w} * a2 * a2 * (1.0 + 4.0 * q);"),
            format!("let a = 1.0 - q; return -{l} * 20.0 * a * a * a;"),
            Some(format!(
                "let a = 1.0 - q; return {l} * (-20.0 * a * a * (1.0 - 4.0 * q) - {dm1} * 20.0 * a * a * a);"
            )),
        ),
    };
    let mut out = String::new();
    let _ = writeln!(out, "fn {name}_w(r: f32) -> f32 {{\n  {head}  {wf}\n}}");
    let _ = writeln!(out, "fn {name}_gf(r: f32) -> f32 {{\n  {head}  {gf}\n}}");
    if let Some(lap) = lap {
        let _ = writeln!(out, "fn {name}_lap(r: f32) -> f32 {{\n  {head}  {lap}\n}}");
    }
    out
}
