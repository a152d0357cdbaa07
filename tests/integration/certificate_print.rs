//! The printed report as a certificate: headless Chromium prints it, and the first
//! page's text (pdftotext) names the report id, the serial, U with its k and the
//! verdict under the decision rule.

use std::process::Command;

use fogcal::report::html::{AcceptanceLimits, ReportInputs, render_html, report_id};
use fogcal::uncertainty::conformity::{DecisionRule, conformity};

use crate::report_html::{chromium, fitted, meta};

#[test]
fn the_printed_first_page_names_the_id_the_serial_u_with_k_and_the_verdict() {
    let chromium = match chromium() {
        Ok(c) => c,
        Err(why) if std::env::var_os("CI").is_none() => {
            println!("skipped: {why}");
            return;
        }
        Err(why) => panic!("{why}"),
    };
    let f = fitted();
    let mut outcome = f.outcome.clone();
    let v = &outcome.report.verification.after;
    let limits = AcceptanceLimits {
        verification_max_abs_dps: Some(1.5 * v.max_dps.abs().max(v.min_dps.abs())),
        decision_rule: DecisionRule::Guarded,
        ..AcceptanceLimits::default()
    };
    outcome.report.conformity =
        conformity(&outcome.model, &f.verification, &limits, &outcome.report).unwrap();
    let verdict = outcome.report.conformity.as_ref().unwrap().verdict;
    let u = outcome.report.uncertainty.clone().unwrap();
    let meta = meta(limits);
    let inputs =
        ReportInputs::of_outcome(&outcome, &meta, "2026-12-17", &f.modelling, &f.verification);
    let id = report_id(&inputs);
    let html = render_html(&inputs).unwrap();

    let dir = tempfile::tempdir().unwrap();
    let html_path = dir.path().join("report.html");
    std::fs::write(&html_path, html).unwrap();
    let pdf = dir.path().join("report.pdf");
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
        .arg(format!(
            "--user-data-dir={}",
            dir.path().join("profile").display()
        ))
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(format!("file://{}", html_path.display()))
        .output()
        .unwrap();
    assert!(
        pdf.exists(),
        "no PDF: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = Command::new("pdftotext")
        .args(["-f", "1", "-l", "1"])
        .arg(&pdf)
        .arg("-")
        .output()
        .expect("pdftotext (poppler-utils)");
    let page1 = String::from_utf8_lossy(&text.stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        page1.contains(&id),
        "report id {id} not on page 1:\n{page1}"
    );
    assert!(page1.contains("OFG-0815"), "{page1}");
    // "U = 0.05607 deg/s (k = 2.04, …": the printed U and k are the report's.
    let after_u = page1.split("U = ").nth(1).expect("U on page 1");
    let printed_u: f64 = after_u.split(' ').next().unwrap().parse().unwrap();
    assert!(
        (printed_u - u.expanded_dps).abs() <= 1e-3 * u.expanded_dps,
        "{after_u}"
    );
    let k = format!("(k = {:.2},", u.coverage_factor);
    assert!(after_u.contains(&k), "{k} not after U: {after_u}");
    assert!(page1.contains(verdict.word()), "{page1}");
    assert!(page1.contains("Guarded acceptance"), "{page1}");
}
