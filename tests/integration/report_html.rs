//! The printable calibration report, rendered from a fit of the bundled sample
//! session: self-contained (no scripts, no external references), with the lab's
//! identification, the inputs' SHA-256, the paper's table and a verdict that follows
//! the acceptance limits; and printed by headless Chromium to a PDF whose first page
//! is not blank.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fogcal::points::CalibrationPoint;
use fogcal::progress::CancelToken;
use fogcal::report::html::{
    AcceptanceLimits, GyroInfo, HealthItem, HealthStatus, LabInfo, NumericalHealth, ReportInputs,
    ReportMeta, render_html,
};
use fogcal::report::{FitOutcome, Setting};
use fogcal::session::batch::compute_job;
use fogcal::session::{JobFile, RunInputs, RunKind, Settings};

use crate::common::SAMPLE;

/// The sample session's points of both runs and the fit, computed once.
pub struct Fitted {
    pub modelling: Vec<CalibrationPoint>,
    pub verification: Vec<CalibrationPoint>,
    pub outcome: FitOutcome,
}

/// The fit of the sample session through the session core, with the comparison
/// models: spread searched by cross-validation, goal 1e-4.
pub fn fitted() -> &'static Fitted {
    static FIT: OnceLock<Fitted> = OnceLock::new();
    FIT.get_or_init(|| {
        let dir = Path::new(SAMPLE);
        let run = |r: RunKind| RunInputs {
            turntable: Some(dir.join(format!("{}_turntable.csv", r.as_str()))),
            thermostat: Some(dir.join(format!("{}_thermostat.csv", r.as_str()))),
            ..RunInputs::default()
        };
        let mut settings = Settings::default();
        settings.model.spread = Setting::Auto;
        settings.model.goal = Setting::Given(1e-4);
        settings.model.compare = true;
        let job = JobFile::new(
            run(RunKind::Modelling),
            run(RunKind::Verification),
            settings,
        );
        let (session, outcome) = compute_job(&job, &mut |_| {}, &CancelToken::new()).unwrap();
        let sets = session.sets().unwrap();
        Fitted {
            modelling: sets.modelling(),
            verification: sets.verification(),
            outcome: (*outcome).clone(),
        }
    })
}

pub fn meta(limits: AcceptanceLimits) -> ReportMeta {
    ReportMeta {
        gyro: GyroInfo {
            serial: "OFG-0815".into(),
            kind: "open-loop FOG, simulated".into(),
            notes: "Sample session bundled with fogcal (simulated data).".into(),
        },
        lab: LabInfo {
            operator: "A. Technician".into(),
            lab: "Gyro Lab <B>".into(),
        },
        limits,
    }
}

/// The report of the sample fit with `limits`, a health section, dated 2026-12-17.
pub fn html(limits: AcceptanceLimits) -> String {
    let f = fitted();
    let meta = meta(limits);
    let health = NumericalHealth {
        items: vec![HealthItem {
            name: "largest |weight|".into(),
            value: "12.5 deg/s".into(),
            status: Some(HealthStatus::Ok),
            note: String::new(),
        }],
    };
    let mut inputs = ReportInputs::of_outcome(
        &f.outcome,
        &meta,
        "2026-12-17",
        &f.modelling,
        &f.verification,
    );
    inputs.health = Some(&health);
    render_html(&inputs).unwrap()
}

fn limits_around_the_result(factor: f64) -> AcceptanceLimits {
    let v = &fitted().outcome.report.verification.after;
    AcceptanceLimits {
        verification_rms_dps: Some(v.rms_dps * factor),
        verification_max_abs_dps: Some(v.max_dps.abs().max(v.min_dps.abs()) * factor),
        verification_min_rms_reduction_pct: None,
        ..AcceptanceLimits::default()
    }
}

#[test]
fn the_report_is_one_self_contained_file_without_scripts() {
    let html = html(AcceptanceLimits::default());
    let lower = html.to_lowercase();
    assert!(!lower.contains("<script"), "no scripts");
    for external in [
        "src=", "href=", "url(", "@import", "<link", "<img", "<iframe", "<object",
    ] {
        assert!(!lower.contains(external), "external reference '{external}'");
    }
    // The only URL is the SVG namespace, which names no resource to fetch.
    let without_ns = lower.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    assert!(!without_ns.contains("http:") && !without_ns.contains("https:"));
    assert!(lower.contains("<style>") && lower.contains("@page"));
    // User text is escaped.
    assert!(html.contains("Gyro Lab &lt;B&gt;"));
}

#[test]
fn the_report_carries_the_identification_inputs_and_the_papers_table() {
    let f = fitted();
    let r = &f.outcome.report;
    let html = html(AcceptanceLimits::default());
    for text in [
        "OFG-0815",
        "open-loop FOG, simulated",
        "A. Technician",
        "2026-12-17",
        &format!("fogcal {}", env!("CARGO_PKG_VERSION")),
        "No verdict",
        "largest |weight|",
    ] {
        assert!(html.contains(text), "missing '{text}'");
    }
    for file in &r.provenance.input_files {
        assert_eq!(file.sha256.len(), 64);
        assert!(
            html.contains(&file.sha256),
            "missing the hash of {}",
            file.name
        );
    }
    // The verification RMS before and after, as the report's table prints them
    // (four decimals, U+2212 for minus).
    let v = &r.verification;
    for x in [
        v.before.rms_dps,
        v.after.rms_dps,
        v.before.max_dps,
        v.after.min_dps,
    ] {
        let s = format!("{x:.4}").replace('-', "\u{2212}");
        assert!(html.contains(&s), "missing {s}");
    }
    // K0 with six significant digits.
    let k0 = f.outcome.model.nominal().k0_v_per_dps;
    let decimals = (5 - k0.abs().log10().floor() as i64) as usize;
    let k0_text = format!("{k0:.decimals$} V/(deg/s)");
    assert!(html.contains(&k0_text), "K0 {k0_text}");
    // Every figure the report promises is there, as inline SVG.
    for id in [
        "fig8",
        "fig9",
        "fig10",
        "fig11",
        "fig12",
        "delta_map",
        "cv_curve",
        "mse_neurons",
        "sf_k",
        "comparison",
    ] {
        assert!(
            html.contains(&format!("<figure id=\"{id}\"><svg")),
            "missing figure {id}"
        );
    }
    assert!(html.contains("nonlinearity [ppm]") && html.contains("asymmetry [ppm]"));
}

#[test]
fn the_verdict_follows_the_limits_and_states_its_decision_rule() {
    let pass = html(limits_around_the_result(1.01));
    assert!(pass.contains("<span class=\"word\">PASS</span>"));
    assert!(pass.contains("Decision rule") && pass.contains("Simple acceptance"));
    let fail = html(limits_around_the_result(0.99));
    assert!(fail.contains("<span class=\"word\">FAIL</span>"));
    assert_eq!(fail.matches("<td class=\"fail\">fail</td>").count(), 2);
    let only_rms = AcceptanceLimits {
        verification_rms_dps: Some(1e-9),
        ..AcceptanceLimits::default()
    };
    assert_eq!(
        html(only_rms)
            .matches("<td class=\"fail\">fail</td>")
            .count(),
        1
    );
    let f = fitted();
    let bad = meta(AcceptanceLimits {
        verification_rms_dps: Some(-1.0),
        ..AcceptanceLimits::default()
    });
    let err = render_html(&ReportInputs::of_outcome(
        &f.outcome,
        &bad,
        "2026-12-17",
        &f.modelling,
        &f.verification,
    ))
    .unwrap_err();
    assert!(
        err.to_string().contains("verification_rms_dps = -1"),
        "{err}"
    );
}

#[test]
fn report_metadata_reads_the_job_file_keys_and_refuses_unknown_ones() {
    let m: ReportMeta = serde_json::from_str(
        r#"{"gyro": {"serial": "S1", "type": "VG910"}, "limits": {"verification_rms_dps": 0.05}}"#,
    )
    .unwrap();
    assert_eq!(
        (m.gyro.serial.as_str(), m.gyro.kind.as_str()),
        ("S1", "VG910")
    );
    assert_eq!(m.limits.verification_rms_dps, Some(0.05));
    assert_eq!(m.lab, LabInfo::default());
    let err = serde_json::from_str::<ReportMeta>(r#"{"gyro": {"serail": "S1"}}"#).unwrap_err();
    assert!(err.to_string().contains("serail"), "{err}");
}

/// The Chromium binary, or why the print test cannot run.
pub fn chromium() -> Result<PathBuf, String> {
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        if let Ok(out) = Command::new("which").arg(name).output()
            && out.status.success()
        {
            return Ok(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()));
        }
    }
    Err("chromium is not installed (scripts/install-system-deps.sh installs it)".into())
}

/// Dark pixels of a binary PPM (P6) image, as a fraction.
fn ink_fraction(ppm: &[u8]) -> f64 {
    // Header: "P6", width, height, maxval, each followed by whitespace.
    let mut fields = Vec::new();
    let mut i = 0;
    while fields.len() < 4 {
        while ppm[i].is_ascii_whitespace() {
            i += 1;
        }
        let start = i;
        while !ppm[i].is_ascii_whitespace() {
            i += 1;
        }
        fields.push(String::from_utf8_lossy(&ppm[start..i]).into_owned());
    }
    assert_eq!(fields[0], "P6");
    let pixels = &ppm[i + 1..];
    let dark = pixels
        .chunks(3)
        .filter(|p| p.iter().map(|&c| u32::from(c)).sum::<u32>() < 600)
        .count();
    dark as f64 / (pixels.len() / 3) as f64
}

#[test]
fn the_report_prints_to_pdf_and_its_first_page_is_not_blank() {
    let chromium = match chromium() {
        Ok(c) => c,
        Err(why) if std::env::var_os("CI").is_none() => {
            println!("skipped: {why}");
            return;
        }
        Err(why) => panic!("{why}"),
    };
    let dir = tempfile::tempdir().unwrap();
    let html_path = dir.path().join("report.html");
    std::fs::write(&html_path, html(limits_around_the_result(1.5))).unwrap();
    // FOGCAL_REPORT_OUT=DIR keeps the HTML and the PDF there, to look at.
    let keep = std::env::var_os("FOGCAL_REPORT_OUT").map(PathBuf::from);
    let pdf = dir.path().join("report.pdf");
    let profile = dir.path().join("profile");
    let out = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-pdf-header-footer",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(format!("file://{}", html_path.display()))
        .output()
        .unwrap();
    assert!(
        pdf.exists(),
        "chromium wrote no PDF: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    if let Some(keep) = &keep {
        std::fs::create_dir_all(keep).unwrap();
        std::fs::copy(&html_path, keep.join("report.html")).unwrap();
        std::fs::copy(&pdf, keep.join("report.pdf")).unwrap();
    }
    let info = Command::new("pdfinfo")
        .arg(&pdf)
        .output()
        .expect("pdfinfo (poppler-utils)");
    let info = String::from_utf8_lossy(&info.stdout).into_owned();
    let pages: usize = info
        .lines()
        .find_map(|l| l.strip_prefix("Pages:"))
        .and_then(|n| n.trim().parse().ok())
        .unwrap_or_else(|| panic!("no page count in:\n{info}"));
    // Identification, tables, model and eleven figures: several pages, not dozens.
    assert!((5..=16).contains(&pages), "{pages} pages");
    let page1 = dir.path().join("page1");
    let status = Command::new("pdftoppm")
        .args(["-r", "40", "-f", "1", "-l", "1", "-singlefile"])
        .arg(&pdf)
        .arg(&page1)
        .status()
        .expect("pdftoppm (poppler-utils)");
    assert!(status.success());
    let ink = ink_fraction(&std::fs::read(page1.with_extension("ppm")).unwrap());
    assert!(
        ink > 0.01,
        "page 1 is blank: {:.4} of its pixels are dark",
        ink
    );
}
