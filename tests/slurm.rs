//! The sharded map on a real Slurm cluster: contrib/slurm/map.sbatch as a job
//! array of 4 shards of a 12 × 8 map, the dependent merge job waited for with
//! `sbatch --wait`, and the merged map compared byte for byte with the map of
//! a single process (docs/slurm.md).
//!
//! It needs a cluster, so it is `#[ignore]`d: `cargo test --release` lists it
//! as ignored. `.ci/run` starts a one-node cluster (`.ci/slurm-up`) and runs it
//! with `-- --include-ignored`; there, and wherever it is asked to run, a
//! cluster that does not answer (`sinfo` missing, or no usable node) fails it.

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

mod common;
use common::{command, repo};

const MAP_ARGS: &str = "--x operating.speed_rpm --x-range 600:1400:12 \
    --y operating.error_amplitude --y-range 0.02:0.09:8 --direction up \
    --preset jump-hysteresis --set solver.transient_periods=40 \
    --set solver.recorded_periods=48 --set solver.rtol=1e-7";

/// Why no cluster is usable here, or None when a node is idle.
fn no_cluster() -> Option<String> {
    let o = match Command::new("sinfo").args(["-h", "-o", "%T"]).output() {
        Ok(o) => o,
        Err(e) => {
            return Some(format!(
                "sinfo cannot run ({e}); start a cluster with .ci/slurm-up"
            ));
        }
    };
    let states = String::from_utf8_lossy(&o.stdout).trim().to_string();
    if !o.status.success() {
        let err = String::from_utf8_lossy(&o.stderr);
        return Some(format!("sinfo failed: {}", err.trim()));
    }
    let usable = states.lines().any(|s| {
        ["idle", "mixed", "alloc", "completing"]
            .iter()
            .any(|u| s.starts_with(u))
    });
    (!usable).then(|| format!("no usable node (sinfo states: {states:?})"))
}

fn run(cmd: &mut Command) -> Output {
    let o = cmd.output().expect("run");
    assert!(
        o.status.success(),
        "{cmd:?} failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn sbatch(dir: &Path, args: &[&str]) -> Command {
    let script = repo("contrib/slurm/map.sbatch");
    let mut c = Command::new("sbatch");
    c.current_dir(dir)
        .args(["--parsable", "--cpus-per-task=1", "--time=10"])
        .args(args)
        .arg(script)
        .env("GEARSCOPE", env!("CARGO_BIN_EXE_gearscope"))
        .env("MAP_DIR", dir.join("map"))
        .env("MAP_ARGS", MAP_ARGS);
    c
}

fn logs(dir: &Path) -> String {
    let mut s = String::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        if e.path().extension().is_some_and(|x| x == "log") {
            s += &format!(
                "{}:\n{}\n",
                e.path().display(),
                std::fs::read_to_string(e.path()).unwrap_or_default()
            );
        }
    }
    s
}

#[test]
#[ignore = "needs a Slurm cluster: sudo .ci/slurm-up, then -- --include-ignored (.ci/run does both)"]
fn slurm_array_of_shards_merges_into_the_single_process_map() {
    if let Some(why) = no_cluster() {
        panic!("this test needs a Slurm cluster, and {why}");
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let o = run(&mut sbatch(d, &["--array=0-3", "--output=shard-%a.log"]));
    let jid = String::from_utf8_lossy(&o.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap()
        .to_string();
    // The merge job runs after all four tasks succeeded; --wait returns when it ends.
    let dep = format!("--dependency=afterok:{jid}");
    let mut merge = sbatch(d, &["--wait", &dep, "--output=merge.log"]);
    merge.arg("merge").stdout(std::process::Stdio::null());
    let start = Instant::now();
    let mut child = merge.spawn().unwrap();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(300) {
            let _ = Command::new("scancel").arg(&jid).status();
            let _ = child.kill();
            panic!("the Slurm jobs did not finish in 300 s\n{}", logs(d));
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(status.success(), "merge job failed\n{}", logs(d));
    for k in 0..4 {
        assert!(
            d.join(format!("map/part-{k:05}.json")).is_file(),
            "part {k}\n{}",
            logs(d)
        );
    }
    let merged = std::fs::read_to_string(d.join("map/map.json")).unwrap();
    let single = d.join("single.json");
    let mut cmd = command();
    cmd.arg("map")
        .args(MAP_ARGS.split_whitespace())
        .args(["--format", "json", "--output"])
        .arg(&single);
    run(&mut cmd);
    assert_eq!(merged, std::fs::read_to_string(&single).unwrap());
    assert!(merged.lines().filter(|l| l.starts_with("{\"ix\"")).count() == 96);
    assert!(d.join("map/map.svg").is_file());
    println!(
        "slurm: 4 shards of a 12 × 8 map merged in {:.1} s",
        start.elapsed().as_secs_f64()
    );
}
