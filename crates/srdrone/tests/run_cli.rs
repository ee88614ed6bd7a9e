//! `srdrone run`: refining a given (flawed) plan on the simulator, the
//! per-iteration narrative and the HTML report; bad input; and the same
//! run flown over MAVLink against `srdrone sim serve` on loopback.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use crate::util::{bin, repo_root, sim_serve};

fn task(name: &str) -> String {
    repo_root().join("tasks").join(name).display().to_string()
}

#[test]
fn run_refines_a_given_flawed_plan_and_reports_every_iteration() {
    let out_dir = tempfile::tempdir().unwrap();
    let plan = repo_root().join("tasks/plans/t01-flaw-wrong-direction.xml");
    let out = Command::new(bin())
        .args(["run", "--task", &task("t01-forward-then-left.toml")])
        .arg("--plan")
        .arg(&plan)
        .args(["--llm", "offline", "--no-experience", "--seed", "1"])
        .arg("--out")
        .arg(out_dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Per iteration: the tree diff, T_sem, the verdict and the edits.
    assert!(stdout.contains("== iteration 0"), "{stdout}");
    assert!(stdout.contains("== iteration 1"), "{stdout}");
    assert!(stdout.contains("-- evidence ("), "{stdout}");
    assert!(stdout.contains("-- verdict: FAILURE"), "{stdout}");
    assert!(stdout.contains("-- verdict: SUCCESS"), "{stdout}");
    assert!(stdout.contains("-- experiences and edits"), "{stdout}");
    assert!(stdout.contains("-- tree diff"), "{stdout}");
    assert!(stdout.contains("MoveLeft"), "{stdout}");
    assert!(stdout.contains("== result: SUCCESS"), "{stdout}");
    // The report: pictures of every iteration, trees, experiences added.
    let html = std::fs::read_to_string(out_dir.path().join("report.html")).unwrap();
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.path().join("report.json")).unwrap())
            .unwrap();
    let n = report["iterations"].as_array().unwrap().len();
    assert!(n >= 2);
    assert_eq!(report["from_given_plan"], true);
    for i in 0..n {
        assert!(
            html.contains(&format!("iter-{i}/flight-top.svg")),
            "iteration {i}"
        );
        assert!(out_dir
            .path()
            .join(format!("iter-{i}/flight-top.svg"))
            .exists());
        assert!(out_dir.path().join(format!("iter-{i}/plan.xml")).exists());
    }
    assert!(html.contains("Experiences added"));
    assert!(html.contains("Tree diff from the previous plan"));
    assert!(html.contains("MoveRight") && html.contains("MoveLeft"));
}

#[test]
fn run_rejects_a_bad_plan_file_and_a_bad_vehicle() {
    let out = Command::new(bin())
        .args(["run", "--task", &task("t01-forward-then-left.toml")])
        .args(["--plan", "/nonexistent/plan.xml", "--no-experience"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("/nonexistent/plan.xml"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = Command::new(bin())
        .args(["run", "--task", &task("t01-forward-then-left.toml")])
        .args(["--vehicle", "carrier-pigeon", "--no-experience"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("unknown --vehicle"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // An invalid given plan never flies: the run ends with its issues.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.xml");
    std::fs::write(
        &bad,
        r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence><TakeOff takeoff_target="0;0;1"/><Teleport/></Sequence></BehaviorTree></root>"#,
    )
    .unwrap();
    let out = Command::new(bin())
        .args(["run", "--task", &task("t01-forward-then-left.toml")])
        .arg("--plan")
        .arg(&bad)
        .args(["--no-experience", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["success"], false);
    assert_eq!(v["stop"], "no_valid_plan");
    assert!(
        v["stop_detail"].as_str().unwrap().contains("Teleport"),
        "{v}"
    );
    assert_eq!(v["iterations"], 0);
}

/// `srdrone run --vehicle mavlink:URL` against `srdrone sim serve` gets the
/// verdict of the simulator run (bounded: the served sim stops by itself).
#[test]
fn run_over_mavlink_matches_the_simulator_verdict() {
    let t = task("t01-forward-then-left.toml");
    let sim = Command::new(bin())
        .args(["run", "--task", &t, "--llm", "offline", "--no-experience"])
        .args(["--seed", "1", "--iterations", "0", "--json"])
        .output()
        .unwrap();
    let sim_v: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    let (mut server, port) = sim_serve(Path::new(&t), "1", "120");
    // PX4-style OFFBOARD needs the setpoint stream to run a moment first.
    std::thread::sleep(Duration::from_millis(2500));
    let mav = Command::new(bin())
        .args(["run", "--task", &t, "--llm", "offline", "--no-experience"])
        .args(["--seed", "1", "--iterations", "0", "--json"])
        .arg("--vehicle")
        .arg(format!("mavlink:udpout:127.0.0.1:{port}"))
        .output()
        .unwrap();
    let _ = server.kill();
    let _ = server.wait();
    let mav_v: serde_json::Value = serde_json::from_slice(&mav.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}\n{}",
            String::from_utf8_lossy(&mav.stdout),
            String::from_utf8_lossy(&mav.stderr)
        )
    });
    assert_eq!(mav_v["vehicle"], format!("mavlink:udpout:127.0.0.1:{port}"));
    assert_eq!(mav_v["stop"], sim_v["stop"], "mavlink {mav_v}\nsim {sim_v}");
    assert_eq!(
        mav_v["judged"], sim_v["judged"],
        "mavlink {mav_v}\nsim {sim_v}"
    );
    assert_eq!(
        mav_v["oracle"], sim_v["oracle"],
        "mavlink {mav_v}\nsim {sim_v}"
    );
    assert_eq!(mav_v["success"], sim_v["success"]);
}

/// The loop over MAVLink across iterations: a flawed plan fails, is
/// repaired and flies again, after the vehicle is brought back to the start
/// by retracing its path (`--reset fly`) or by resetting the served
/// simulator (`--reset sim`). Both get the simulator run's verdicts,
/// iteration by iteration. The two runs fly at once on two ports.
#[test]
fn run_over_mavlink_brings_the_vehicle_back_between_iterations() {
    let t = task("t01-forward-then-left.toml");
    let plan = repo_root().join("tasks/plans/t01-flaw-wrong-direction.xml");
    let args = |c: &mut Command| {
        c.args(["run", "--task", &t, "--llm", "offline", "--no-experience"])
            .args(["--seed", "1", "--iterations", "2", "--json"])
            .arg("--plan")
            .arg(&plan);
    };
    let mut sim = Command::new(bin());
    args(&mut sim);
    let sim = sim.output().unwrap();
    let sim_v: serde_json::Value = serde_json::from_slice(&sim.stdout).unwrap();
    assert_eq!(sim_v["oracle"], serde_json::json!([false, true]), "{sim_v}");
    let runs: Vec<_> = ["fly", "sim"]
        .into_iter()
        .map(|reset| {
            let (server, port) = sim_serve(Path::new(&t), "1", "200");
            let mut c = Command::new(bin());
            args(&mut c);
            c.args(["--reset", reset])
                .arg("--vehicle")
                .arg(format!("mavlink:udpout:127.0.0.1:{port}"));
            std::thread::spawn(move || {
                let mut server = server;
                std::thread::sleep(Duration::from_millis(2500));
                let out = c.output().unwrap();
                let _ = server.kill();
                let _ = server.wait();
                (reset, out)
            })
        })
        .collect();
    for h in runs {
        let (reset, out) = h.join().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
            panic!(
                "--reset {reset}: {e}: {}\n{stderr}",
                String::from_utf8_lossy(&out.stdout)
            )
        });
        assert_eq!(
            v["oracle"], sim_v["oracle"],
            "--reset {reset}: {v}\n{stderr}"
        );
        assert_eq!(
            v["judged"], sim_v["judged"],
            "--reset {reset}: {v}\n{stderr}"
        );
        assert_eq!(
            v["stop"], "judged_success",
            "--reset {reset}: {v}\n{stderr}"
        );
        assert_eq!(out.status.code(), Some(0), "--reset {reset}: {stderr}");
        if reset == "fly" {
            assert!(
                stderr.contains("flying back to the start along the last flight's path")
                    && stderr.contains("back at the start (NWU"),
                "{stderr}"
            );
        }
    }
}
