mod common;
use common::steer::*;
use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Command, Generator};

#[test]
fn explore() {
    let mut g = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let (mut werr, mut zmin, mut fzmin, mut ov, mut dv, mut amax) =
        (0.0f64, 1.0f64, 1.0f64, 0, 0.0f64, 0.0f64);
    let mut last_v = nalgebra::Vector3::zeros();
    let mut worst_t = 0.0;
    let t_circle = 2.0 * std::f64::consts::PI / 0.2;
    run(
        &mut g,
        45.0,
        |t| {
            if t < 0.5 {
                Command::default()
            } else if t < 0.5 + t_circle {
                walk(0.2, 0.0, 0.2)
            } else {
                stop()
            }
        },
        |g, o| {
            werr = werr.max(window_error(g));
            let h = support(g);
            let d = depth(&h, &o.zmp.xy());
            if d < zmin {
                zmin = d;
                worst_t = o.time;
            }
            fzmin = fzmin.min(depth(&h, &o.feasible_zmp.xy()));
            if feet_overlap(g) {
                ov += 1;
            }
            dv = dv.max((o.com_vel - last_v).norm());
            last_v = o.com_vel;
            amax = amax.max(o.com_acc.xy().norm());
        },
    );
    eprintln!("window err {werr:e} zmp depth min {zmin} at {worst_t} feasible {fzmin} overlaps {ov} dv {dv} amax {amax}");
}
