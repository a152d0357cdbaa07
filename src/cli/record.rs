//! `fogcal record verify DUMP.bin`: check a calibration record (for example one read
//! back from a unit's EEPROM on the production line) and say what it is, or why it is
//! not valid (exit status 1).

use std::path::PathBuf;

use fogcal::firmware::files::temperature_text;
use fogcal::firmware::{RecordModel, eval, model_id_hex};

/// `fogcal record …`.
#[derive(Debug, clap::Args)]
pub struct RecordCommand {
    #[command(subcommand)]
    command: RecordSub,
}

#[derive(Debug, clap::Subcommand)]
enum RecordSub {
    /// Check a calibration record: magic, version, length, CRC-32, model id, every
    /// field and number, then its four check vectors.
    Verify(VerifyArgs),
}

/// Arguments of `fogcal record verify`.
#[derive(Debug, clap::Args)]
pub struct VerifyArgs {
    /// The record's bytes (`calibration.bin`, or a dump of the EEPROM or flash
    /// sector, exactly the record's length).
    #[arg(value_name = "DUMP.bin")]
    pub dump: PathBuf,
}

pub fn run(cmd: RecordCommand) -> anyhow::Result<()> {
    match cmd.command {
        RecordSub::Verify(args) => verify(&args),
    }
}

fn verify(args: &VerifyArgs) -> anyhow::Result<()> {
    let m = RecordModel::load(&args.dump)?;
    let r = &m.record;
    let id = &r.identity;
    let e = &r.eval;
    let bound = id.f32_bound_dps;
    for (k, v) in r.vectors.iter().enumerate() {
        let (rate, status) = eval::<false>(e, v.u_v, v.t_c);
        let off = (rate - v.rate_dps).abs();
        let within = off <= bound; // false for a NaN rate
        if status != v.status || (v.rate_dps.is_finite() && !within) {
            anyhow::bail!(
                "{}: check vector #{k} at u = {} V, T = {} °C gives {rate} deg/s ({}) but the \
                 record expects {} deg/s ({}) within {bound:e}: the record's numbers are wrong",
                args.dump.display(),
                v.u_v,
                v.t_c,
                status.c_name(),
                v.rate_dps,
                v.status.c_name()
            );
        }
    }
    let [v0, v1, v2] = id.fogcal_version;
    let date = jiff::Timestamp::from_second(i64::from(id.date_unix_s))
        .map_or_else(|_| id.date_unix_s.to_string(), |t| t.to_string());
    let figure = |x: f32| {
        if x.is_nan() {
            "not measured".to_owned()
        } else {
            format!("{x:.4} deg/s")
        }
    };
    println!(
        "{}: valid calibration record, {} bytes",
        args.dump.display(),
        m.bytes.len()
    );
    println!("model id           {}", model_id_hex(&r.model_id()));
    println!(
        "serial             {}",
        if id.serial.is_empty() {
            "(none)"
        } else {
            &id.serial
        }
    );
    println!("calibrated         {date} (fogcal {v0}.{v1}.{v2})");
    println!("temperature input  {}", temperature_text(id.temperature));
    println!(
        "in range           u {} … {} V, T {} … {} °C",
        e.range[0], e.range[1], e.range[2], e.range[3]
    );
    println!("out of range       {}", e.policy.as_str());
    println!(
        "model              {} target, trend {}, {} neurons",
        e.target.as_str(),
        e.trend.as_ref().map_or("none".to_owned(), |t| t.describe()),
        e.neurons.len()
    );
    println!(
        "verification       RMS {}, max {}",
        figure(id.verification_rms_dps),
        figure(id.verification_max_dps)
    );
    println!(
        "check vectors      {} of {} agree within the float32 bound {bound:.3e} deg/s",
        r.vectors.len(),
        r.vectors.len(),
    );
    Ok(())
}
