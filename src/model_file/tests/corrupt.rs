//! Every kind of broken model file is refused with an error naming the file and the
//! field.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::example_model;
use crate::model_file::{
    CalibrationModel, LoadError, MAX_FILE_BYTES, MAX_NEURONS, ModelError, Target,
};

/// The example model as a JSON value.
fn good() -> Value {
    serde_json::to_value(example_model(Target::Error)).unwrap()
}

/// Write `text` as `broken.json` in `dir` and load it.
fn load_text(dir: &Path, text: &str) -> (PathBuf, LoadError) {
    let path = dir.join("broken.json");
    fs::write(&path, text).unwrap();
    let err = CalibrationModel::load(&path).unwrap_err();
    (path, err)
}

/// Load `value` after `edit`, expecting an error whose message names the file.
fn load_edited(edit: impl FnOnce(&mut Value)) -> LoadError {
    let dir = tempfile::tempdir().unwrap();
    let mut v = good();
    edit(&mut v);
    let (path, err) = load_text(dir.path(), &serde_json::to_string_pretty(&v).unwrap());
    assert!(
        err.to_string().contains(&path.display().to_string()),
        "{err}"
    );
    err
}

fn assert_field(err: &LoadError, path: &str) {
    match err {
        LoadError::Field { field, .. } => assert_eq!(field, path, "{err}"),
        other => panic!("expected a field error at {path}, got {other:?}"),
    }
    assert!(err.to_string().contains(path), "{err}");
}

#[test]
fn the_unedited_file_loads() {
    let err = CalibrationModel::from_json(good().to_string().as_bytes(), Path::new("m.json"));
    assert_eq!(err.unwrap(), example_model(Target::Error));
}

#[test]
fn a_truncated_file_says_it_ends_early() {
    let dir = tempfile::tempdir().unwrap();
    let text = serde_json::to_string_pretty(&good()).unwrap();
    let (_, err) = load_text(dir.path(), &text[..text.len() / 2]);
    assert!(matches!(err, LoadError::Truncated { .. }), "{err:?}");
    assert!(err.to_string().contains("truncated"), "{err}");
}

#[test]
fn a_csv_file_is_not_json() {
    let dir = tempfile::tempdir().unwrap();
    let (_, err) = load_text(dir.path(), "temperature_c,rate_dps\n20,10\n");
    assert!(matches!(err, LoadError::NotJson { .. }), "{err:?}");
    // The parser gives up on line 1 (reading `t` as the start of `true`).
    assert!(err.to_string().contains(":1, column 2"), "{err}");
}

#[test]
fn another_json_document_is_not_a_fogcal_model() {
    let err = load_edited(|v| *v = json!({"hello": "world"}));
    assert!(
        matches!(&err, LoadError::Format { found, .. } if found == "missing"),
        "{err}"
    );
    let err = load_edited(|v| v["format"] = json!("fogcal-points"));
    assert!(matches!(&err, LoadError::Format { found, .. } if found == "\"fogcal-points\""));
    assert!(err.to_string().contains("fogcal-model"), "{err}");
}

#[test]
fn a_newer_schema_version_is_refused_by_number() {
    let err = load_edited(|v| v["schema_version"] = json!(2));
    assert!(
        matches!(err, LoadError::Version { found: 2, .. }),
        "{err:?}"
    );
}

#[test]
fn a_nan_weight_in_any_spelling_names_the_weight() {
    // JSON has no NaN or infinity: writers emit null, a string, or an overflowing number.
    let err = load_edited(|v| v["network"]["weights"][1] = Value::Null);
    assert_field(&err, "network.weights[1]");
    let err = load_edited(|v| v["network"]["weights"][1] = json!("NaN"));
    assert_field(&err, "network.weights[1]");

    let dir = tempfile::tempdir().unwrap();
    let marker = 123456.789;
    let mut v = good();
    v["network"]["weights"][1] = json!(marker);
    let text = serde_json::to_string(&v)
        .unwrap()
        .replace("123456.789", "1e999");
    let (_, err) = load_text(dir.path(), &text);
    assert_field(&err, "network.weights[1]");
    assert!(err.to_string().contains("out of range"), "{err}");
}

#[test]
fn arrays_that_disagree_with_the_neuron_count_are_refused() {
    let err = load_edited(|v| {
        v["network"]["weights"].as_array_mut().unwrap().pop();
    });
    assert!(
        matches!(
            &err,
            LoadError::Invalid { source, .. }
                if matches!(&**source, ModelError::LengthMismatch { field, len: 2, neurons: 3 }
                    if field == "network.weights")
        ),
        "{err:?}"
    );
    let err = load_edited(|v| v["network"]["neurons"] = json!(4));
    assert!(
        err.to_string().contains("network.centres has 3 entries"),
        "{err}"
    );
    let err = load_edited(|v| v["network"]["centres"][0] = json!([0.5]));
    assert_field(&err, "network.centres[0]");
}

#[test]
fn an_absurd_neuron_count_is_refused_before_the_arrays_are_read() {
    let err = load_edited(|v| v["network"]["neurons"] = json!(1_000_000_000u64));
    assert!(
        matches!(
            err,
            LoadError::TooManyNeurons {
                claimed: 1_000_000_000,
                ..
            }
        ),
        "{err:?}"
    );
    // An array longer than the cap is refused even when the count does not claim it.
    let err = load_edited(|v| v["network"]["weights"] = json!(vec![0; MAX_NEURONS + 1]));
    assert_field(&err, "network.weights");
}

#[test]
fn a_file_over_the_size_cap_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.json");
    let f = fs::File::create(&path).unwrap();
    f.set_len(MAX_FILE_BYTES + 1).unwrap();
    let err = CalibrationModel::load(&path).unwrap_err();
    assert!(matches!(err, LoadError::TooLarge { .. }), "{err:?}");
}

#[test]
fn a_non_positive_b_or_zero_k0_is_refused() {
    let err = load_edited(|v| v["network"]["b"] = json!(-1.0));
    assert!(
        err.to_string()
            .contains("network.b = -1: expected a positive"),
        "{err}"
    );
    let err = load_edited(|v| v["network"]["b"] = json!(2.0));
    assert!(
        matches!(&err, LoadError::Invalid { source, .. } if matches!(**source, ModelError::BiasSpread { .. })),
        "{err}"
    );
    let err = load_edited(|v| v["nominal"]["k0_v_per_dps"] = json!(0.0));
    assert!(
        matches!(&err, LoadError::Invalid { source, .. } if matches!(**source, ModelError::ScaleFactor(_))),
        "{err}"
    );
}

#[test]
fn wrong_names_units_and_unknown_fields_are_refused() {
    let err = load_edited(|v| v["inputs"]["variables"][1]["unit"] = json!("K"));
    assert!(
        err.to_string().contains("inputs.variables[1].unit = \"K\""),
        "{err}"
    );
    let err = load_edited(|v| v["inputs"]["variables"][0]["half_range"] = json!(0.0));
    assert!(
        err.to_string().contains("inputs.variables[0].half_range"),
        "{err}"
    );
    let err = load_edited(|v| v["target"] = json!("bias"));
    assert_field(&err, "target");
    let err = load_edited(|v| v["network"]["output_bais"] = json!(0.0));
    assert_field(&err, "network.output_bais");
    assert!(err.to_string().contains("unknown field"), "{err}");
}
