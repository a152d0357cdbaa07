//! `fogcal points --turntable F [--thermostat F] [mapping and plateau flags] --out points.csv`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use fogcal::fsio::{Overwrite, ensure_writable, write_atomic_with};
use fogcal::import::TempUsed;
use fogcal::points::table::write_points;
use fogcal::points::{Extraction, PlateauParams};
use fogcal::progress::Progress;

use fogcal::points::table::{TEMP_COLUMN_KEY, TEMP_SOURCE_KEY};

use super::import_args::{MappingArgs, PlateauArgs, extract_from_logs};

/// Turntable logs smaller than this are read without a progress display, bytes.
const PROGRESS_FROM_BYTES: u64 = 8 << 20;

/// Unstable-temperature warnings listed one by one before summarising the rest.
const MAX_WARNINGS: usize = 10;

/// Arguments of `fogcal points`.
#[derive(Debug, clap::Args)]
pub struct PointsArgs {
    /// Turntable log (CSV: time, commanded rate, measured rate, gyro voltage, temperature).
    #[arg(long, value_name = "FILE")]
    pub turntable: PathBuf,
    /// Thermostat log (CSV: time, set point, chamber temperature), joined by time when
    /// the turntable log has no temperature column.
    #[arg(long, value_name = "FILE")]
    pub thermostat: Option<PathBuf>,
    #[command(flatten)]
    pub mapping: MappingArgs,
    #[command(flatten)]
    pub plateau: PlateauArgs,
    /// Points file to write (CSV).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Replace `--out` if it exists.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: PointsArgs) -> anyhow::Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    ensure_writable(&args.out, overwrite)?;
    let params = args.plateau.params()?;
    let mut shown = ProgressLine::new(args.turntable.display().to_string());
    let extraction = extract_from_logs(
        &args.turntable,
        args.thermostat.as_deref(),
        &args.mapping,
        params,
        &mut |p| shown.update(p),
    );
    shown.finish();
    let extraction = extraction?;
    let comments = provenance(&extraction, params);
    write_atomic_with(&args.out, overwrite, |w| {
        write_points(w, &extraction.points, &comments)
    })?;
    report(&extraction, params, &args.out);
    Ok(())
}

/// The `#` comment lines recording where the points came from.
fn provenance(x: &Extraction, params: PlateauParams) -> Vec<String> {
    let s = &x.summary;
    let c = &s.import.columns;
    let mut lines = vec![
        format!("fogcal {} points", env!("CARGO_PKG_VERSION")),
        format!(
            "turntable log: {} ({}; {} rows, {})",
            s.import.file.display(),
            s.import.dialect,
            s.import.rows,
            s.import.span
        ),
        format!(
            "columns: time '{}', command {}, rate '{}', voltage '{}'",
            c.time,
            c.command
                .as_deref()
                .map_or("none".to_owned(), |h| format!("'{h}'")),
            c.rate,
            c.voltage
        ),
    ];
    if let Some(t) = &s.thermostat {
        lines.push(format!(
            "thermostat log: {} ({} rows, {})",
            t.file.display(),
            t.rows,
            t.span
        ));
    }
    lines.push(match &s.import.temperature {
        TempUsed::Gyro { column } => format!("temperature: turntable log column '{column}'"),
        TempUsed::Chamber { file, column } => format!(
            "temperature: thermostat log {} column '{column}', interpolated in time",
            file.display()
        ),
    });
    lines.push(format!(
        "{TEMP_SOURCE_KEY}{}",
        s.import.temperature.source()
    ));
    lines.push(format!(
        "{TEMP_COLUMN_KEY}{}",
        s.import.temperature.column()
    ));
    if s.import.skipped_rows > 0 {
        let lines_list: Vec<String> = s.import.skipped_lines.iter().map(u64::to_string).collect();
        lines.push(format!(
            "skipped rows: {} (lines {}{})",
            s.import.skipped_rows,
            lines_list.join(", "),
            if s.import.skipped_rows > s.import.skipped_lines.len() as u64 {
                ", …"
            } else {
                ""
            }
        ));
    }
    lines.push(format!(
        "plateaus: settle {} s, min dwell {} s, rate tolerance {} deg/s, temperature tolerance {} °C, max gap {} s",
        params.settle_s(),
        params.min_dwell_s(),
        params.rate_tol_dps(),
        params.temp_tol_c(),
        params.max_gap_s()
    ));
    lines.push(format!(
        "{} plateaus ({} too short dropped, {} with unstable temperature)",
        s.plateaus, s.rejected_short, s.unstable
    ));
    lines
}

/// The summary on stdout and the import notices and unstable-temperature warnings
/// on stderr.
fn report(x: &Extraction, params: PlateauParams, out: &std::path::Path) {
    let s = &x.summary;
    for w in &s.warnings {
        eprintln!("fogcal: warning: {w}");
    }
    println!(
        "{}: {} rows → {} plateaus ({} too short dropped) → {}",
        s.import.file.display(),
        s.import.rows,
        s.plateaus,
        s.rejected_short,
        out.display()
    );
    let unstable: Vec<_> = x.points.iter().filter(|p| !p.temp_stable).collect();
    // With the chamber's temperature from a thermostat log sampled less often than a
    // plateau lasts, the span is that of the interpolation between readings (possibly
    // across a set-point change), not a sign that the chamber had not settled.
    let sparse = match (&s.thermostat, s.import.temperature.source()) {
        (Some(th), fogcal::import::TempSource::Chamber) => Some(th.interval_s),
        _ => None,
    };
    for p in unstable.iter().take(MAX_WARNINGS) {
        let why = match sparse {
            Some(step) if step >= p.t_end_s - p.t_start_s => format!(
                "the thermostat log samples only every {step} s, longer than this plateau's \
                 {} s, so its temperature is interpolated between readings around it \
                 (give a thermostat log sampled more often, or use the gyro's own sensor \
                 with --temp-source gyro)",
                p.t_end_s - p.t_start_s
            ),
            _ => "the chamber had not settled".to_owned(),
        };
        eprintln!(
            "fogcal: warning: temperature not stable on the plateau at {:.3} deg/s, {:.2} °C \
             (t = {}…{} s): it moved {:.2} °C (tolerance {} °C); {why}",
            p.rate_dps,
            p.temperature_c,
            p.t_start_s,
            p.t_end_s,
            p.temp_span_c,
            params.temp_tol_c()
        );
    }
    if unstable.len() > MAX_WARNINGS {
        eprintln!(
            "fogcal: warning: … and {} more plateaus with unstable temperature (see the temp_stable column)",
            unstable.len() - MAX_WARNINGS
        );
    }
}

/// A one-line percentage on stderr for large files.
struct ProgressLine {
    name: String,
    last_percent: Option<u64>,
}

impl ProgressLine {
    fn new(name: String) -> Self {
        Self {
            name,
            last_percent: None,
        }
    }

    fn update(&mut self, p: Progress) {
        let (Some(total), Some(fraction)) = (p.total, p.fraction()) else {
            return;
        };
        if total < PROGRESS_FROM_BYTES {
            return;
        }
        let percent = (fraction * 100.0) as u64;
        if self.last_percent == Some(percent) {
            return;
        }
        self.last_percent = Some(percent);
        let mut err = std::io::stderr();
        let end = if err.is_terminal() { "\r" } else { "\n" };
        let _ = write!(err, "reading {}: {percent:>3}%{end}", self.name);
    }

    fn finish(&self) {
        if self.last_percent.is_some() && std::io::stderr().is_terminal() {
            eprintln!();
        }
    }
}
