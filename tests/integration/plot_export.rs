//! The workbench's plot export: PNG drawn off-screen at the chosen size and SVG, both
//! written in the frame of the click, from the library's figure code.
#![cfg(feature = "gui")]

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fogcal::app::WorkbenchApp;
use fogcal::points::SetRole;

fn settled_workbench() -> Harness<'static, WorkbenchApp> {
    let mut h = crate::gui::workbench();
    crate::gui::settle(&mut h);
    h
}

/// Width, height and RGBA pixels of a PNG file.
fn read_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    assert_eq!(info.color_type, png::ColorType::Rgba);
    (info.width, info.height, buf)
}

#[test]
fn a_plot_is_written_as_png_at_the_chosen_size_and_as_svg_in_the_frame_of_the_click() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = settled_workbench();
    h.get_by_label("Export").click();
    h.run();
    h.get_by_role_and_label(Role::TextInput, "folder")
        .set_text_value_accesskit(&dir.path().display().to_string());
    h.get_by_role_and_label(Role::SpinButton, "width")
        .set_value_accesskit(640.0);
    h.get_by_role_and_label(Role::SpinButton, "height")
        .set_value_accesskit(360.0);
    h.run();
    h.get_by_label("Fig. 12").click();
    // One frame: the click is handled and both files are written, with no further
    // input (no pointer move, no screenshot round trip).
    h.step();
    let (png, svg) = (
        dir.path().join("fogcal_fig12.png"),
        dir.path().join("fogcal_fig12.svg"),
    );
    assert!(png.exists() && svg.exists(), "{:?}", h.state().errors());
    // FOGCAL_REPORT_OUT=DIR keeps the two files there, to look at.
    if let Some(keep) = std::env::var_os("FOGCAL_REPORT_OUT").map(std::path::PathBuf::from) {
        std::fs::create_dir_all(&keep).unwrap();
        std::fs::copy(&png, keep.join("fig12.png")).unwrap();
        std::fs::copy(&svg, keep.join("fig12.svg")).unwrap();
    }
    let (w, ht, rgba) = read_png(&png);
    assert_eq!((w, ht), (640, 360));
    let inked = rgba
        .chunks(4)
        .filter(|p| p[0] < 128 && p[1] < 128 && p[2] < 128)
        .count();
    assert!(
        inked > 500,
        "the PNG shows axes and text ({inked} dark pixels)"
    );
    // The SVG is the same figure: one circle per verification point, plus one per
    // temperature in the legend.
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<?xml") && svg_text.contains("viewBox=\"0 0 640 360\""));
    assert!(svg_text.contains("Fig. 12"));
    let shown = &h.state().trained().unwrap().points;
    let verification = shown
        .points
        .iter()
        .filter(|p| p.set == SetRole::Verification);
    let groups: std::collections::BTreeSet<usize> = verification.clone().map(|p| p.group).collect();
    assert_eq!(
        svg_text.matches("<circle").count(),
        verification.count() + groups.len()
    );
    // Exporting again asks before replacing both files.
    h.run();
    h.get_by_label("Fig. 12").click();
    h.run();
    h.get_by_label("Replace").click();
    h.run();
    assert!(h.state().errors().is_empty(), "{:?}", h.state().errors());
}

#[test]
fn the_png_svg_button_above_a_shown_plot_writes_both_files() {
    let dir = tempfile::tempdir().unwrap();
    let mut h = settled_workbench();
    h.get_by_label("Export").click();
    h.run();
    h.get_by_role_and_label(Role::TextInput, "folder")
        .set_text_value_accesskit(&dir.path().display().to_string());
    h.run();
    h.get_by_label("Results").click();
    h.run();
    h.get_all_by_label("PNG/SVG").next().unwrap().click();
    h.step();
    let written: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let pngs: Vec<&String> = written.iter().filter(|n| n.ends_with(".png")).collect();
    assert_eq!(pngs.len(), 1, "{written:?} {:?}", h.state().errors());
    let svg = pngs[0].replace(".png", ".svg");
    assert!(written.contains(&svg), "{written:?}");
    let (w, ht, _) = read_png(&dir.path().join(pngs[0]));
    assert_eq!((w, ht), (1600, 900), "the default size");
}
