//! The compiled-in exports (`--format c`, `--format lut`) under a symbol prefix
//! (`--name PREFIX`, job key `[settings.firmware] c_prefix`), so that several models
//! link into one image: every external symbol, macro and the include guard carry the
//! prefix, the files are `PREFIX_model.h`/`.c`, and each export gains
//! `fogcal_status PREFIX_eval(float u_v, float t_c, float *rate_dps)` with the
//! out-of-range policy of the records, and includes the shared `fogcal_status.h`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::files::{EVALUATOR_FILES, evaluator_sources, temperature_text};
use super::policy::{OutOfRange, in_range_box};
use super::record::temperature_code;
use crate::fsio::{Overwrite, ensure_writable, write_atomic};
use crate::model_file::CalibrationModel;
use crate::model_file::export_c::{ExportError, Precision, c_source_with};
use crate::model_file::export_lut::{Lut, lut_source};

/// The prefix of the exports when `--name` is not given.
pub const DEFAULT_PREFIX: &str = "fogcal";

/// Longest prefix accepted, characters.
pub const MAX_PREFIX_LEN: usize = 24;

/// Why a prefix is not usable.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "--name '{prefix}': expected a C identifier of at most {MAX_PREFIX_LEN} characters, \
     a lowercase letter then lowercase letters, digits or '_' (for example gx)"
)]
pub struct PrefixError {
    /// The prefix given.
    pub prefix: String,
}

/// Check `prefix`: `[a-z][a-z0-9_]*`, at most [`MAX_PREFIX_LEN`] characters.
pub fn check_prefix(prefix: &str) -> Result<(), PrefixError> {
    let mut chars = prefix.chars();
    let ok = prefix.len() <= MAX_PREFIX_LEN
        && chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(PrefixError {
            prefix: prefix.to_owned(),
        })
    }
}

/// `PREFIX_model.h` and `PREFIX_model.c`.
pub fn file_names(prefix: &str) -> [String; 2] {
    [format!("{prefix}_model.h"), format!("{prefix}_model.c")]
}

/// `text` with every `fogcal_` symbol and `FOGCAL_` macro under `prefix`.
fn rename(text: &str, prefix: &str) -> String {
    if prefix == DEFAULT_PREFIX {
        return text.to_owned();
    }
    text.replace("fogcal_", &format!("{prefix}_"))
        .replace("FOGCAL_", &format!("{}_", prefix.to_ascii_uppercase()))
}

/// Insert the identity macros and the status API's declarations before the header's
/// closing include guard.
fn with_eval_declarations(header: &str, prefix: &str, model: &CalibrationModel) -> String {
    let up = prefix.to_ascii_uppercase();
    let p = model.provenance();
    let source = temperature_code(p.temperature.as_ref().map(|t| t.source));
    let serial: String = p
        .serial
        .as_deref()
        .unwrap_or("")
        .chars()
        .filter(|c| c.is_ascii_graphic() || *c == ' ')
        .map(|c| if c == '"' || c == '\\' { '_' } else { c })
        .collect::<String>()
        .replace("*/", "*_");
    let decl = format!(
        "/* Which temperature to feed as t_c: {}. */\n\
         #define {up}_TEMPERATURE_SOURCE {source}u /* 0 not recorded, 1 gyro sensor, 2 chamber */\n\
         /* The gyro's serial (\"\" when none was given). */\n\
         #define {up}_SERIAL \"{serial}\"\n\n\
         /* Status API: the compensated rate under the out-of-range policy, as\n \
         * fogcal_eval does for a record (fogcal_status.h). */\n\
         #include \"fogcal_status.h\"\n\n\
         #ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n\
         fogcal_status {prefix}_eval(float u_v, float t_c, float *rate_dps);\n\n\
         #ifdef __cplusplus\n}}\n#endif\n\n",
        temperature_text(p.temperature.as_ref().map(|t| t.source))
    );
    match header.rfind("#endif") {
        Some(at) => format!("{}{decl}{}", &header[..at], &header[at..]),
        None => format!("{header}{decl}"),
    }
}

/// `PREFIX_eval`'s definition: NaN/infinite inputs, the in-range box, the policy.
fn eval_definition(range: [f64; 4], prefix: &str, ty: &str, policy: OutOfRange) -> String {
    let [u_lo, u_hi, t_lo, t_hi] = range.map(|x| x as f32);
    let mut s = String::new();
    let _ = write!(
        s,
        "\n#include <math.h> /* NAN */\n\n/* In range: u {u_lo:e} … {u_hi:e} V, T {t_lo:e} … {t_hi:e} °C. */\n\
         static const float {prefix}_in_range_box[4] = {{{u_lo:e}f, {u_hi:e}f, {t_lo:e}f, {t_hi:e}f}};\n\n\
         /* Out-of-range policy: {policy}. */\n\
         fogcal_status {prefix}_eval(float u_v, float t_c, float *rate_dps)\n{{\n\
         \x20   const float *g = {prefix}_in_range_box;\n\
         \x20   float u = u_v, t = t_c;\n\
         \x20   const float d = (u_v - u_v) + (t_c - t_c);\n\
         \x20   if (!(d == 0.0f)) {{\n\
         \x20       *rate_dps = NAN;\n\
         \x20       return FOGCAL_INVALID_INPUT;\n\
         \x20   }}\n\
         \x20   if (g[0] <= u_v && u_v <= g[1] && g[2] <= t_c && t_c <= g[3]) {{\n\
         \x20       *rate_dps = (float){prefix}_rate_dps(({ty})u_v, ({ty})t_c);\n\
         \x20       return FOGCAL_OK;\n\
         \x20   }}\n",
        policy = policy.as_str()
    );
    s.push_str(match policy {
        OutOfRange::Clamp => {
            "    u = u_v < g[0] ? g[0] : (u_v > g[1] ? g[1] : u_v);\n\
             \x20   t = t_c < g[2] ? g[2] : (t_c > g[3] ? g[3] : t_c);\n"
        }
        OutOfRange::Extrapolate | OutOfRange::Nan => "",
    });
    match policy {
        OutOfRange::Nan => s.push_str(
            "    (void)u;\n    (void)t;\n    *rate_dps = NAN;\n    return FOGCAL_OUT_OF_RANGE;\n}\n",
        ),
        OutOfRange::Clamp | OutOfRange::Extrapolate => {
            let _ = write!(
                s,
                "    *rate_dps = (float){prefix}_rate_dps(({ty})u, ({ty})t);\n    return {};\n}}\n",
                if policy == OutOfRange::Clamp {
                    "FOGCAL_CLAMPED"
                } else {
                    "FOGCAL_OUT_OF_RANGE"
                }
            );
        }
    }
    s
}

/// Header and source of `--format c` under `prefix` with the status API.
pub fn c_named(
    model: &CalibrationModel,
    precision: Precision,
    prefix: &str,
    policy: OutOfRange,
) -> (String, String) {
    let code = c_source_with(model, precision);
    let ty = match precision {
        Precision::F32 => "float",
        Precision::F64 => "double",
    };
    let header = with_eval_declarations(&rename(&code.header, prefix), prefix, model);
    let source =
        rename(&code.source, prefix) + &eval_definition(in_range_box(model), prefix, ty, policy);
    (header, source)
}

/// Header, source and CSV of `--format lut` under `prefix` with the status API.
pub fn lut_named(
    model: &CalibrationModel,
    table: &Lut,
    prefix: &str,
    policy: OutOfRange,
) -> (String, String, String) {
    let (header, source, csv) = lut_source(model, table);
    let header = with_eval_declarations(&rename(&header, prefix), prefix, model);
    // The table covers the modelling range only: beyond it (the records' 2 % margin
    // included) its value is the clamped one, so the policy applies from there.
    let [u, t] = &model.inputs().variables;
    let range = [u.min, u.max, t.min, t.max];
    let source = rename(&source, prefix) + &eval_definition(range, prefix, "float", policy);
    (header, source, csv)
}

/// Write `files` (name, text) and `fogcal_status.h` into `dir`; the paths.
pub fn write_named(
    dir: &Path,
    files: &[(String, String)],
    overwrite: Overwrite,
) -> Result<Vec<PathBuf>, ExportError> {
    std::fs::create_dir_all(dir).map_err(|source| ExportError::CreateDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let [(status_name, status_text), ..] = evaluator_sources();
    debug_assert_eq!(status_name, EVALUATOR_FILES[0]);
    let mut all: Vec<(String, String)> = files.to_vec();
    all.push((status_name.to_owned(), status_text));
    let paths: Vec<PathBuf> = all.iter().map(|(n, _)| dir.join(n)).collect();
    // fogcal_status.h is the same for every export: another export's copy may stay.
    for (p, (n, text)) in paths.iter().zip(&all) {
        let same = n == status_name && std::fs::read_to_string(p).is_ok_and(|t| &t == text);
        if !same {
            ensure_writable(p, overwrite)?;
        }
    }
    for (p, (n, text)) in paths.iter().zip(&all) {
        let same = n == status_name && std::fs::read_to_string(p).is_ok_and(|t| &t == text);
        if !same {
            write_atomic(p, text.as_bytes(), overwrite)?;
        }
    }
    Ok(paths)
}
