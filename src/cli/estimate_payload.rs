//! `dragline estimate-payload`: the payload in the bucket from measured hoist and drag rope
//! tensions (load pins, motor current), by `payload::estimate`.

use super::common::{PayloadArgs, RigArgs, TypedCommand};
use super::units::{angle_arg, length_arg, Typed};
use super::Failure;
use clap::Args;
use dragline::payload::{estimate, EstimateError, Measured, PayloadEstimate};
use dragline::settle::Command;
use serde::Serialize;

#[derive(Debug, Args)]
pub struct EstimatePayloadArgs {
    /// Commanded hoist rope length from the drum (m, or `ft` suffix).
    #[arg(long, value_parser = length_arg, allow_hyphen_values = true)]
    pub hoist: Typed<f64>,
    /// Commanded drag rope length from the drum (m, or `ft` suffix).
    #[arg(long, value_parser = length_arg, allow_hyphen_values = true)]
    pub drag: Typed<f64>,
    /// Boom azimuth (rad, or `deg` suffix).
    #[arg(long, default_value = "0", value_parser = angle_arg, allow_hyphen_values = true)]
    pub azimuth: Typed<f64>,
    /// Measured hoist rope tension at the rig's hoist measuring point (N).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub hoist_tension: f64,
    /// Measured drag rope tension at the rig's drag measuring point (N).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub drag_tension: f64,
    /// 1σ of each measured tension (N); the rig file's `measurements.*.sigma` if omitted.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub sigma: Option<f64>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// Print stable JSON (schema `dragline-payload/1`) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The JSON document `dragline estimate-payload --json` prints.
#[derive(Debug, Serialize)]
struct PayloadOutput<'a> {
    schema: &'static str,
    rig: String,
    rig_name: &'a str,
    command: &'a Command,
    estimate: &'a PayloadEstimate,
}

/// The exit code of a refusal: the input's fault (2) or the data's (3).
fn failure(e: EstimateError) -> Failure {
    match e {
        EstimateError::NotDetermined(_) => Failure::refused(e.to_string()),
        _ => Failure::input(e.to_string()),
    }
}

pub fn run(a: &EstimatePayloadArgs) -> Result<(), Failure> {
    let (rig, _) = a.rig.load()?;
    let cmd = Command {
        hoist_length_m: a.hoist.si,
        drag_length_m: a.drag.si,
        boom_azimuth_rad: a.azimuth.si,
        payload: None,
    };
    let no_payload = PayloadArgs {
        payload_mass: None,
        payload_cg: None,
    };
    let typed = TypedCommand {
        hoist: &a.hoist.text,
        drag: &a.drag.text,
        azimuth: &a.azimuth.text,
        payload: &no_payload,
    };
    cmd.validate(&rig.limits)
        .map_err(|e| Failure::input(typed.refused(&e)))?;
    let m = Measured {
        hoist_tension_n: a.hoist_tension,
        drag_tension_n: a.drag_tension,
        sigma_n: a.sigma,
    };
    let e = estimate(&rig, &cmd, &m, None).map_err(failure)?;
    if a.json {
        let out = PayloadOutput {
            schema: "dragline-payload/1",
            rig: a.rig.source(),
            rig_name: &rig.name,
            command: &cmd,
            estimate: &e,
        };
        let text = serde_json::to_string_pretty(&out).map_err(|e| Failure::other(e.to_string()))?;
        println!("{text}");
    } else {
        print_human(&a.rig.source(), &cmd, &e);
    }
    Ok(())
}

fn print_human(source: &str, c: &Command, e: &PayloadEstimate) {
    println!(
        "dragline estimate-payload: hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad  [{source}]",
        c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad
    );
    let zero = if e.at_zero {
        " (held at 0: the tensions are lighter than an empty bucket's)"
    } else {
        ""
    };
    println!(
        "payload: {:.4} kg ± {:.4} kg (1 sigma){zero}",
        e.mass_kg, e.mass_sigma_kg
    );
    match (e.cg_x_m, e.cg_x_sigma_m) {
        (Some(x), Some(s)) => println!(
            "cg:      x {x:.4} m ± {s:.4} m along the bucket (bucket frame), estimated"
        ),
        _ => println!(
            "cg:      assumed at ({:.4}, {:.4}, {:.4}) m, the rig's payload CG: the tensions do not determine it here",
            e.cg_m[0], e.cg_m[1], e.cg_m[2]
        ),
    }
    println!(
        "fit:     measured hoist {:.4} N, drag {:.4} N (sigma {} N, {} N); model {:.4} N, {:.4} N; residual {:.3e} N; {} iterations, {}",
        e.measured_n[0],
        e.measured_n[1],
        e.sigma_n[0],
        e.sigma_n[1],
        e.predicted_n[0],
        e.predicted_n[1],
        e.residual_n,
        e.iterations,
        if e.converged { "converged" } else { "NOT converged" }
    );
}
