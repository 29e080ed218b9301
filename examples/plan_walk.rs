//! Generate the CoM/ZMP trajectory of a contact plan and write it as CSV.
//!
//! ```text
//! cargo run --release --example plan_walk [-- PLAN.toml [OUT.csv]]
//! ```
//! Without arguments: the bundled default plan (paper §IV-B walk), written to
//! `target/plan_walk.csv`.

use multicontact_com::fmi::qp_status_code;
use multicontact_com::generator::limb::Limb;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, Output, StepInput};
use std::io::Write;

fn row(out: &mut impl Write, o: &Output) -> std::io::Result<()> {
    write!(
        out,
        "{:.3},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
        o.time,
        o.phase,
        o.com.x,
        o.com.y,
        o.com.z,
        o.com_vel.x,
        o.com_vel.y,
        o.com_vel.z,
        o.zmp.x,
        o.zmp.y,
        o.planned_zmp.x,
        o.planned_zmp.y,
        o.omega[0],
        o.timing_shift,
        qp_status_code(&o.qp_status) as f64,
    )?;
    for l in Limb::ALL {
        let lo = &o.limbs[l.index()];
        write!(
            out,
            ",{},{:.6},{:.6},{:.6},{:.4},{:.3}",
            lo.in_contact as u8, lo.position.x, lo.position.y, lo.position.z, lo.ratio.z, lo.wrench.force.z
        )?;
    }
    writeln!(out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let plan = match args.first() {
        Some(path) => Plan::from_toml_str(&std::fs::read_to_string(path)?)?,
        None => Plan::default_plan(),
    };
    let out_path = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "target/plan_walk.csv".to_string());
    if let Some(dir) = std::path::Path::new(&out_path).parent() {
        std::fs::create_dir_all(dir)?;
    }
    let params = Params::default();
    let mut gen = Generator::new(params.clone(), plan)?;
    let end = gen.timeline().start(gen.timeline().len()) + 2.0 * params.preview_time();
    let mut file = std::io::BufWriter::new(std::fs::File::create(&out_path)?);
    write!(file, "t,phase,com_x,com_y,com_z,com_vx,com_vy,com_vz,zmp_x,zmp_y,plan_zmp_x,plan_zmp_y,omega_x,timing_shift,qp_status")?;
    for l in Limb::ALL {
        let n = l.fmi_name();
        write!(file, ",{n}_contact,{n}_x,{n}_y,{n}_z,{n}_ratio_z,{n}_fz")?;
    }
    writeln!(file)?;
    row(&mut file, gen.output())?;
    let input = StepInput::default();
    let mut max_err: f64 = 0.0;
    while gen.time() < end {
        let o = gen.step(&input)?;
        max_err = max_err.max((o.zmp.xy() - o.planned_zmp.xy()).norm());
        row(&mut file, o)?;
    }
    let o = gen.output();
    println!(
        "wrote {out_path}: {} cycles, {:.2} s; final CoM ({:.3}, {:.3}, {:.3}) m; max |ZMP − planned| {:.4} m",
        o.cycle, o.time, o.com.x, o.com.y, o.com.z, max_err
    );
    Ok(())
}
