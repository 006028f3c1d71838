//! End to end: the real `gearscope` binary in a tmux pseudo-terminal.
//!
//! Opens the explorer with no arguments, waits for the first result, moves a
//! slider, types a value and sees the regime panel and the charts change,
//! saves a preset under a temporary `GEARSCOPE_CONFIG_DIR`, opens another
//! preset and reopens the saved one, then quits and checks that the terminal
//! is restored (alternate screen left, the shell's earlier output back). On
//! the way: the stiffness line, a too-small window and back, the bifurcation
//! view up and both ways (`d`). A second session presses Ctrl-C during a
//! two-way sweep.
//!
//! Further sessions: every signal the explorer catches (TERM, INT, HUP, QUIT,
//! USR1, USR2, ALRM, PIPE, ABRT, VTALRM, PROF, XCPU, XFSZ, IO, PWR, STKFLT,
//! the first and last real-time signal) sent to the running explorer (exit
//! code 128 + n, terminal modes and alternate screen restored), a panic on the UI thread, `o j j Enter` typed in one burst, and
//! a 10 000-key burst (the final parameters' result on screen, memory within
//! 2× of the start, no CPU once settled), and `c` continuing the current orbit
//! in the background (the explorer answering keys meanwhile, Esc stopping it).
//!
//! They need tmux, so they are `#[ignore]`d: `cargo test --release` lists them
//! as ignored, `cargo test --release -- --include-ignored` runs them (as
//! `.ci/run` does, after installing tmux), and without tmux they then fail.

use std::process::Command;
use std::time::{Duration, Instant};

mod common;

const W: usize = 100;
const H: usize = 30;
/// Column where the chart area starts at 100 columns (the left panel is 38 wide).
const CHARTS_X: usize = 38;

/// The test's terminal: a tmux session on its own server (tests/common).
type Session = common::tmux::Tmux;

/// The characters of `screen` in columns `x0..x1` of rows `y0..y1`.
fn region(screen: &str, x0: usize, x1: usize, y0: usize, y1: usize) -> String {
    screen
        .lines()
        .skip(y0)
        .take(y1 - y0)
        .map(|l| l.chars().skip(x0).take(x1 - x0).collect::<String>() + "\n")
        .collect()
}

/// Fails the test unless tmux runs here.
fn require_tmux() {
    common::require_program("tmux", &["-V"], "install it (apt-get install tmux)");
}

/// The shell the session starts: a plain prompt and the test's config dir.
fn shell_command(config: &std::path::Path) -> String {
    format!(
        "env GEARSCOPE_CONFIG_DIR='{}' PS1='$ ' TERM=xterm-256color sh",
        config.display()
    )
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn explore_save_reopen_and_quit_in_a_real_terminal() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_gearscope");
    let s = session("main", config.path());

    // The main command opens the explorer on the default preset.
    s.type_text(&format!("'{bin}'; echo EXIT-CODE=$?"));
    s.keys(&["Enter"]);
    let first = s.wait("the first result", 60, |t| {
        t.contains("done in") && t.contains("x(τ)")
    });
    assert_eq!(
        s.tmux(&["display", "-p", "-t", &s.name, "#{alternate_on}"])
            .trim(),
        "1"
    );
    assert_eq!(s.mouse_flags(), "11010", "mouse reporting on while running");
    for want in [
        "backlash b",
        "0.5 mm",
        "error ampl. fe",
        "0.04",
        "1000 rpm",
        "damping ζ",
        "regime",
        "Poincaré",
        "spectrum",
        "k_m ",
        " N/m",
        "k1/k_m ",
        "f_mesh ",
    ] {
        assert!(first.contains(want), "missing {want:?}:\n{first}");
    }
    assert!(!first.contains("NaN"), "{first}");

    // Too small a window gets a message, and the screen comes back.
    s.tmux(&["resize-window", "-t", &s.name, "-x", "60", "-y", "20"]);
    s.wait("the too-small message", 30, |t| {
        t.contains("terminal too small")
    });
    s.tmux(&[
        "resize-window",
        "-t",
        &s.name,
        "-x",
        &W.to_string(),
        "-y",
        &H.to_string(),
    ]);
    s.wait("the screen after resizing back", 30, |t| {
        !t.contains("too small") && t.contains("x(τ)") && t.contains("f_mesh")
    });

    // The bifurcation view sweeps up, then both ways (d) with a down branch.
    s.keys(&["b"]);
    s.wait("the upward sweep", 120, |t| {
        t.contains("bifurcation up ↑") && t.contains("values in")
    });
    s.keys(&["d", "d"]);
    s.wait("the two-way sweep", 120, |t| {
        t.contains("bifurcation both ↕") && t.contains("• down") && t.contains("d both ↕")
    });
    s.keys(&["d"]);
    s.wait("back to up", 30, |t| t.contains("bifurcation up ↑"));
    s.keys(&["b"]);
    s.wait("the charts", 30, |t| t.contains("x(τ)"));

    // Move a slider: backlash 0.5 → 0.51 mm, recomputed.
    s.keys(&["l"]);
    s.wait("the moved slider's result", 60, |t| {
        t.contains("0.51 mm") && t.contains("done in")
    });

    // Type a value exactly: error amplitude 0.04 → 0.2; regime and charts change.
    s.keys(&["j", "Enter"]);
    s.wait("the value dialog", 30, |t| t.contains("set error ampl. fe"));
    s.keys(&["BSpace"; 12]);
    s.type_text("0.2");
    s.keys(&["Enter"]);
    let moved = s.wait("the typed value's result", 60, |t| {
        t.contains(" 0.2 ") && t.contains("done in") && !t.contains("set error ampl")
    });
    assert_ne!(
        region(&first, CHARTS_X, W, 0, H - 1),
        region(&moved, CHARTS_X, W, 0, H - 1),
        "the charts changed"
    );
    assert_ne!(
        region(&first, 0, CHARTS_X, 16, H - 1),
        region(&moved, 0, CHARTS_X, 16, H - 1),
        "the regime panel changed"
    );

    // A bad typed value shows a message and keeps running.
    s.keys(&["Enter"]);
    s.keys(&["BSpace"; 12]);
    s.type_text("99");
    s.keys(&["Enter"]);
    s.wait("the refusal", 30, |t| t.contains("not allowed"));
    // (Wait after Escape: Escape followed at once by a key reads as Alt+key.)
    s.keys(&["Escape"]);
    s.wait("the dialog to close", 30, |t| !t.contains("set error ampl"));

    // Save under a name (atomic write into the temporary config dir).
    s.keys(&["s"]);
    s.wait("the save dialog", 30, |t| t.contains("save preset"));
    s.keys(&["BSpace"; 30]);
    s.type_text("e2e-lab");
    s.keys(&["Enter"]);
    s.wait("the saved message", 30, |t| t.contains("saved"));
    let saved = config.path().join("presets").join("e2e-lab.toml");
    let text = std::fs::read_to_string(&saved).expect("the preset file was written");
    assert!(
        text.contains("error_amplitude = 0.2") && text.contains("backlash_mm = 0.51"),
        "{text}"
    );

    // Go to another preset, then reopen the saved one.
    s.keys(&["n"]);
    s.wait("the next built-in preset", 30, |t| !t.contains(" 0.51 mm"));
    // Typing filters the list down to the saved preset.
    s.keys(&["o"]);
    s.type_text("e2e");
    s.wait("the open dialog", 30, |t| {
        t.contains("open preset") && t.contains("e2e-lab")
    });
    s.keys(&["End", "Enter"]);
    s.wait("the reopened preset", 60, |t| {
        t.contains("e2e-lab")
            && t.contains("0.51 mm")
            && t.contains(" 0.2 ")
            && !t.contains("open preset")
    });

    // A broken preset file shows its error and the explorer keeps running.
    std::fs::write(
        config.path().join("presets").join("zz-broken.toml"),
        "version = 1\nspeed_rpm = [\n",
    )
    .unwrap();
    s.keys(&["o"]);
    s.type_text("zz-");
    s.wait("the open dialog", 30, |t| t.contains("zz-broken"));
    s.keys(&["End", "Enter"]);
    s.wait("the broken file's error", 30, |t| {
        t.contains("zz-broken.toml:")
    });
    s.keys(&["Escape"]);
    s.wait("the open dialog to close", 30, |t| {
        !t.contains("open preset")
    });

    // Quit: the terminal is restored.
    s.keys(&["q"]);
    let after = s.wait("the shell after quitting", 30, |t| {
        t.lines().any(|l| l.starts_with("EXIT-CODE="))
    });
    assert!(after.lines().any(|l| l == "EXIT-CODE=0"), "{after}");
    assert!(
        after.contains("READY-42"),
        "the pre-launch screen is back:\n{after}"
    );
    assert!(
        !after.contains("regime"),
        "the explorer's screen is gone:\n{after}"
    );
    assert_eq!(
        s.tmux(&["display", "-p", "-t", &s.name, "#{alternate_on}"])
            .trim(),
        "0"
    );
    s.assert_mouse_off("quit");
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn ctrl_c_during_a_two_way_sweep_restores_the_terminal() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session("ctrlc", config.path());
    s.launch("", "");
    // Sweep the speed both ways and interrupt it while it runs.
    s.keys(&["j", "j", "d", "d", "b"]);
    // (A fast machine may finish it between two looks; Ctrl-C then still quits.)
    s.wait("the two-way sweep", 60, |t| {
        t.contains("sweeping both ↕") || t.contains("• down")
    });
    s.keys(&["C-c"]);
    let (code, after) = s.exit_code();
    assert_eq!(code, 0, "{after}");
    assert!(!after.contains("regime"), "{after}");
    assert_eq!(
        s.tmux(&["display", "-p", "-t", &s.name, "#{alternate_on}"])
            .trim(),
        "0"
    );
    s.assert_mouse_off("Ctrl-C");
}

/// A new detached W×H session running the test shell in `config`.
fn session(tag: &str, config: &std::path::Path) -> Session {
    session_sized(tag, config, W, H)
}

/// A new detached `w`×`h` session running the test shell in `config`.
fn session_sized(tag: &str, config: &std::path::Path, w: usize, h: usize) -> Session {
    let name = format!("gearscope-e2e-{tag}-{}", std::process::id());
    let s = Session::open(name, w, h, &shell_command(config));
    s.resize(w, h);
    s.type_text("echo READY-$((6*7))");
    s.keys(&["Enter"]);
    s.wait("the shell", 30, |t| t.contains("READY-42"));
    s
}

impl Session {
    /// Start the explorer with `args` (shell words) and wait for its first result.
    fn launch(&self, env: &str, args: &str) {
        let bin = env!("CARGO_BIN_EXE_gearscope");
        self.type_text(&format!("{env} '{bin}' {args}; echo EXIT-CODE=$?"));
        self.keys(&["Enter"]);
        self.wait("the first result", 60, |t| {
            t.contains("done in") && t.contains("x(τ)")
        });
    }

    /// The pane's mouse reporting modes (any motion, button motion, standard,
    /// SGR, all): what the explorer switches on, and off when it ends.
    fn mouse_flags(&self) -> String {
        self.format(
            "#{mouse_any_flag}#{mouse_button_flag}#{mouse_standard_flag}#{mouse_sgr_flag}#{mouse_all_flag}",
        )
    }

    /// The terminal reports no mouse events any more.
    fn assert_mouse_off(&self, what: &str) {
        assert_eq!(
            self.mouse_flags(),
            "00000",
            "{what}: mouse reporting left on"
        );
    }

    /// A left click at the 0-based cell (x, y): an SGR press and release, as
    /// a terminal sends them in the explorer's mouse mode.
    fn click(&self, x: usize, y: usize) {
        self.mouse_sgr(0, x, y, 'M');
        self.mouse_sgr(0, x, y, 'm');
    }

    /// One SGR mouse report (`button` 0 left, 32 + 0 a drag, 64 wheel up).
    fn mouse_sgr(&self, button: u8, x: usize, y: usize, end: char) {
        let seq = format!("\x1b[<{button};{};{}{end}", x + 1, y + 1);
        self.type_text(&seq);
    }

    /// The explorer's process id: the pane shell's child.
    fn explorer_pid(&self) -> u32 {
        let shell = self.format("#{pane_pid}");
        let children =
            std::fs::read_to_string(format!("/proc/{shell}/task/{shell}/children")).unwrap();
        children
            .split_whitespace()
            .next()
            .expect("the explorer runs under the pane's shell")
            .parse()
            .unwrap()
    }

    /// Wait for the shell's `EXIT-CODE=` line and return the code.
    fn exit_code(&self) -> (i32, String) {
        let code_of = |t: &str| {
            t.lines()
                .filter(|l| !l.contains("echo EXIT-CODE"))
                .find_map(|l| {
                    l.split_once("EXIT-CODE=")
                        .map(|(_, c)| c.trim().to_string())
                })
        };
        let after = self.wait("the shell after the explorer", 30, |t| code_of(t).is_some());
        let code = code_of(&after).unwrap().parse().unwrap();
        (code, after)
    }

    /// The terminal is as the shell left it: main screen, cursor shown,
    /// canonical mode and echo on (`stty -a` run in the pane).
    fn assert_restored(&self, what: &str) {
        assert_eq!(
            self.format("#{alternate_on}"),
            "0",
            "{what}: alternate screen"
        );
        assert_eq!(self.format("#{cursor_flag}"), "1", "{what}: cursor shown");
        self.assert_mouse_off(what);
        let file = std::env::temp_dir().join(format!("{}-stty.txt", self.name));
        self.type_text(&format!("stty -a > '{}'; echo STTY-DONE", file.display()));
        self.keys(&["Enter"]);
        self.wait("stty", 30, |t| t.lines().any(|l| l == "STTY-DONE"));
        let modes = std::fs::read_to_string(&file).unwrap();
        let _ = std::fs::remove_file(&file);
        for mode in ["icanon", "echo", "isig"] {
            assert!(
                modes.split_whitespace().any(|m| m == mode)
                    && !modes.split_whitespace().any(|m| m == format!("-{mode}")),
                "{what}: {mode} is off after the explorer: {modes}"
            );
        }
    }
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn each_signal_restores_the_terminal_and_exits_128_plus_n() {
    require_tmux();
    // Linux numbers (x86-64 and aarch64); 34 and 64 are SIGRTMIN and SIGRTMAX
    // as glibc gives them to programs.
    let signals = [
        ("TERM", 15),
        ("INT", 2),
        ("HUP", 1),
        ("QUIT", 3),
        ("USR1", 10),
        ("USR2", 12),
        ("ALRM", 14),
        ("PIPE", 13),
        ("ABRT", 6),
        ("VTALRM", 26),
        ("PROF", 27),
        ("XCPU", 24),
        ("XFSZ", 25),
        ("IO", 29),
        ("PWR", 30),
        ("STKFLT", 16),
        ("RTMIN", 34),
        ("RTMAX", 64),
    ];
    for (name, signo) in signals {
        let config = tempfile::tempdir().unwrap();
        let s = session(&format!("sig{name}"), config.path());
        s.launch("", "");
        assert_eq!(s.format("#{alternate_on}"), "1");
        let pid = s.explorer_pid().to_string();
        let sent = Command::new("kill")
            .args([&format!("-{signo}"), &pid])
            .status()
            .unwrap();
        assert!(sent.success());
        let (code, after) = s.exit_code();
        assert_eq!(code, 128 + signo, "SIG{name}:\n{after}");
        assert!(
            !after.contains("regime"),
            "SIG{name}: the explorer's screen is gone\n{after}"
        );
        s.assert_restored(&format!("SIG{name}"));
    }
}

/// Issue 19 item 8: a long `continue` (ζ = 0: tens of seconds) shows a
/// spinner with the elapsed time on a terminal; Ctrl-C ends it.
#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn a_long_continuation_shows_a_spinner_on_a_terminal() {
    require_tmux();
    let bin = env!("CARGO_BIN_EXE_gearscope");
    let config = tempfile::tempdir().unwrap();
    let s = session("contspin", config.path());
    s.type_text(&format!(
        "'{bin}' continue --param operating.speed_rpm --from 900 --to 1100 --set operating.damping_ratio=0 > /dev/null"
    ));
    s.keys(&["Enter"]);
    s.wait("the spinner", 60, |t| {
        t.contains("continuing the orbit in operating.speed_rpm")
    });
    s.keys(&["C-c"]);
    // The shell drops the rest of a list that Ctrl-C interrupts.
    s.type_text("echo EXIT-CODE=$?");
    s.keys(&["Enter"]);
    let (code, after) = s.exit_code();
    assert_eq!(code, 130, "Ctrl-C ends it\n{after}");
}

/// Issue 19 item 7: a stop signal (TSTP, TTIN, TTOU) restores the terminal
/// and stops the explorer; the shell's `fg` continues it on its own screen,
/// redrawn, with the mouse on again; `q` then ends it normally.
#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn stop_signals_restore_the_terminal_and_fg_redraws_the_explorer() {
    require_tmux();
    let bin = env!("CARGO_BIN_EXE_gearscope");
    for (name, signo) in [("TSTP", 20), ("TTIN", 21), ("TTOU", 22)] {
        let config = tempfile::tempdir().unwrap();
        let s = session(&format!("stop{name}"), config.path());
        // Job control on, and no list after the explorer: a stopped job
        // would let the list go on.
        s.type_text(&format!("set -m; '{bin}'"));
        s.keys(&["Enter"]);
        s.wait("the first result", 60, |t| {
            t.contains("done in") && t.contains("x(τ)")
        });
        let pid = s.explorer_pid();
        let sent = Command::new("kill")
            .args([&format!("-{signo}"), &pid.to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let state = || {
            std::fs::read_to_string(format!("/proc/{pid}/stat"))
                .ok()
                .and_then(|t| t.rsplit_once(") ").and_then(|(_, r)| r.chars().next()))
        };
        let deadline = Instant::now() + Duration::from_secs(20);
        while state() != Some('T') {
            assert!(
                Instant::now() < deadline,
                "SIG{name}: not stopped: {:?}",
                state()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        s.wait("the shell's prompt", 20, |t| !t.contains("regime"));
        s.assert_restored(&format!("SIG{name}"));
        s.type_text("fg");
        s.keys(&["Enter"]);
        let back = s.wait("the explorer again", 30, |t| {
            t.contains("regime") && t.contains("x(τ)")
        });
        assert_eq!(
            s.format("#{alternate_on}"),
            "1",
            "SIG{name}: after fg\n{back}"
        );
        assert_eq!(
            s.mouse_flags(),
            "11010",
            "SIG{name}: mouse on again after fg"
        );
        s.keys(&["q"]);
        s.wait("the shell after q", 30, |t| !t.contains("regime"));
        s.type_text("echo EXIT-CODE=$?");
        s.keys(&["Enter"]);
        let (code, after) = s.exit_code();
        assert_eq!(code, 0, "SIG{name}: q after fg\n{after}");
        // A clear screen: the first check's STTY-DONE must not answer the second.
        s.type_text("clear");
        s.keys(&["Enter"]);
        s.wait("a clear screen", 20, |t| !t.contains("STTY-DONE"));
        s.assert_restored(&format!("SIG{name} then q"));
    }
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn a_panic_on_the_ui_thread_restores_the_terminal() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session("panic", config.path());
    let bin = env!("CARGO_BIN_EXE_gearscope");
    s.type_text(&format!(
        "GEARSCOPE_TUI_TEST_PANIC=1 '{bin}'; echo EXIT-CODE=$?"
    ));
    s.keys(&["Enter"]);
    let (code, after) = s.exit_code();
    assert_eq!(code, 101, "{after}");
    assert!(
        after.contains("GEARSCOPE_TUI_TEST_PANIC"),
        "the panic is reported\n{after}"
    );
    s.assert_restored("panic");
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn keys_typed_right_after_o_go_to_the_open_dialog() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session("open-burst", config.path());
    s.launch("", "");
    // One send-keys: o ↓ ↓ Enter arrive together. The list starts with the
    // built-ins, the open one (default) highlighted: two down is the third.
    let third = gearscope::preset::builtin_names()[2];
    s.tmux(&["send-keys", "-t", &s.name, "o", "Down", "Down", "Enter"]);
    s.wait("the third preset", 60, |t| {
        t.contains(&format!("┌ {third} ")) && t.contains("done in") && !t.contains("open preset")
    });
    // The keys did not reach the main screen: the focus is the preset's
    // own (its [explore] focus, else the first slider).
    let focus = gearscope::preset::Preset::builtin(third)
        .unwrap()
        .explore
        .focus
        .and_then(|k| {
            gearscope::preset::sliders()
                .iter()
                .find(|d| d.key == k)
                .map(|d| d.label)
        })
        .unwrap_or("backlash b");
    assert!(
        s.screen().contains(&format!("▶ {focus}")),
        "the focus moved"
    );
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);
}

/// VmRSS of `pid` in kB.
fn rss_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("VmRSS in /proc/PID/status")
}

/// utime + stime of `pid` in clock ticks (all threads).
fn cpu_ticks(pid: u32) -> u64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    // Fields after the command's closing parenthesis; utime and stime are
    // fields 14 and 15 of the line, 12 and 13 after it.
    let rest = &stat[stat.rfind(')').unwrap() + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    f[11].parse::<u64>().unwrap() + f[12].parse::<u64>().unwrap()
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn a_10000_key_burst_ends_on_the_final_result_with_bounded_memory_and_no_cpu() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session("burst", config.path());
    s.launch("", "");
    let pid = s.explorer_pid();
    let rss_start = rss_kb(pid);
    // Eight keys that cancel out (backlash and error amplitude up and down,
    // focus there and back), 1247 times, then 24 × `l`: backlash 0.5 → 0.74.
    let group = ["l", "j", "l", "k", "h", "j", "h", "k"];
    let mut keys: Vec<&str> = group.iter().cycle().take(8 * 1247).copied().collect();
    keys.extend(std::iter::repeat_n("l", 24));
    assert_eq!(keys.len(), 10_000);
    for chunk in keys.chunks(500) {
        let mut args = vec!["-L", &s.name, "send-keys", "-t", &s.name];
        args.extend(chunk);
        let out = Command::new("tmux").args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "tmux send-keys: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        // 500 keys a command, 20 commands within ~0.2 s: still a burst for
        // the explorer, but each command's keys reach tmux's pane before the
        // next arrives (back to back, a whole command was seen to be lost in
        // about 1 run of 6 under load).
        std::thread::sleep(Duration::from_millis(10));
    }
    let burst = s.wait("the final parameters' result", 180, |t| {
        t.contains("0.74 mm") && t.contains("done in") && !t.contains("computing")
    });
    assert!(
        burst.contains("0.04 "),
        "error amplitude back at 0.04\n{burst}"
    );
    // Settled: no CPU over three seconds, memory within 2× of the start.
    std::thread::sleep(Duration::from_millis(500));
    let t0 = cpu_ticks(pid);
    std::thread::sleep(Duration::from_secs(3));
    let t1 = cpu_ticks(pid);
    assert_eq!(t1 - t0, 0, "CPU ticks while idle after the burst");
    let rss_end = rss_kb(pid);
    assert!(
        rss_end <= 2 * rss_start,
        "VmRSS {rss_start} kB at the start, {rss_end} kB after the burst"
    );
    eprintln!(
        "burst: VmRSS {rss_start} → {rss_end} kB, idle CPU ticks {}",
        t1 - t0
    );
    // The screen is what a fresh start at the final parameters shows (the
    // status line, with its timing, aside).
    let bin = env!("CARGO_BIN_EXE_gearscope");
    let shown = Command::new(bin)
        .args(["presets", "show", "default"])
        .output()
        .unwrap();
    let text = String::from_utf8(shown.stdout).unwrap();
    assert!(text.contains("backlash_mm = 0.5\n"), "{text}");
    let file = config.path().join("at-final.toml");
    std::fs::write(
        &file,
        text.replace("backlash_mm = 0.5\n", "backlash_mm = 0.74\n"),
    )
    .unwrap();
    let fresh = session("burst-fresh", config.path());
    fresh.launch("", &format!("tui --preset '{}'", file.display()));
    let want = fresh.screen();
    let got = s.screen();
    assert_eq!(
        region(&got, 0, W, 0, H - 1),
        region(&want, 0, W, 0, H - 1),
        "after the burst vs a fresh start at backlash 0.74"
    );
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);
}

/// Row and column of the first character of `needle` on `screen` (0-based).
fn find(screen: &str, needle: &str) -> Option<(usize, usize)> {
    screen
        .lines()
        .enumerate()
        .find_map(|(y, l)| l.find(needle).map(|b| (l[..b].chars().count(), y)))
}

/// The value shown on the label line of the slider `label`.
fn slider_value(screen: &str, label: &str) -> String {
    let left = screen
        .lines()
        .map(|l| l.chars().take(35).collect::<String>())
        .find(|l| l.contains(label))
        .unwrap_or_else(|| panic!("no {label:?} line:\n{screen}"));
    let after = left.split_once(label).unwrap().1;
    after.trim().trim_end_matches('│').trim().to_string()
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn the_mouse_sets_sliders_loads_map_cells_and_diagram_columns_at_80x24() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session_sized("mouse", config.path(), 80, 24);
    s.launch("", "");
    assert_eq!(s.mouse_flags(), "11010", "mouse reporting on");
    // Click the speed bar's last cell (just left of its "9000" label).
    let screen = s.screen();
    let (x9000, y) = find(&screen, " 9000│").expect("the speed bar");
    s.click(x9000 - 1, y);
    let screen = s.wait("speed at its maximum", 60, |t| {
        t.contains("▶ speed n") && slider_value(t, "speed n") == "9000 rpm" && t.contains("done in")
    });
    // Drag the backlash knob from the bar's first cell to past its end.
    let (x0, y0) = find(&screen, "│  0 ━").expect("the backlash bar");
    let first = x0 + 5;
    s.mouse_sgr(0, first, y0, 'M');
    s.wait("backlash at 0", 30, |t| {
        slider_value(t, "backlash b") == "0 mm"
    });
    s.mouse_sgr(32, first + 10, y0 + 1, 'M');
    s.mouse_sgr(32, 34, y0 + 3, 'M');
    s.mouse_sgr(0, 34, y0 + 3, 'm');
    s.wait("backlash dragged to 0.8", 60, |t| {
        slider_value(t, "backlash b") == "0.8 mm" && t.contains("▶ backlash b")
    });
    // The wheel over the damping line steps it (0.1 → 0.105), focused.
    let (_, yd) = find(&s.screen(), "damping ζ").unwrap();
    s.mouse_sgr(64, 10, yd, 'M');
    s.wait("damping stepped", 30, |t| {
        slider_value(t, "damping ζ") == "0.105" && t.contains("▶ damping ζ")
    });
    // The bifurcation view of error amplitude: click a column of the plot.
    let (_, ye) = find(&s.screen(), "error ampl. fe").unwrap();
    s.click(10, ye);
    s.keys(&["b"]);
    let diagram = s.wait("the sweep", 180, |t| t.contains("values in"));
    let before = slider_value(&diagram, "error ampl. fe");
    s.click(70, 12);
    let after = s.wait("the column's value", 60, |t| {
        slider_value(t, "error ampl. fe") != before
    });
    let now = slider_value(&after, "error ampl. fe");
    assert!(
        after.contains(&format!("now {now}")),
        "the diagram's marker is at the loaded value {now}:\n{after}"
    );
    let v: f64 = now.parse().unwrap();
    assert!(
        v > 0.15 && v <= 0.3,
        "a column right of the middle: {v}\n{after}"
    );
    s.keys(&["b"]);
    // The map view: a click on a cell loads its point into the sliders.
    s.wait("the charts", 30, |t| t.contains("x(τ)"));
    s.keys(&["M"]);
    let map = s.wait("the map view", 30, |t| t.contains("map: error ampl. fe"));
    let (gx, gy) = find(&map, "▀").expect("the map's grid");
    s.click(gx + 2, gy + 1);
    let loaded = s.wait("the loaded cell", 60, |t| {
        slider_value(t, "error ampl. fe") != now && t.contains("current point")
    });
    // The evidence names the cell's x as the slider now shows it.
    let fe = slider_value(&loaded, "error ampl. fe");
    assert!(
        loaded.contains(&format!("error ampl. fe {fe}")),
        "the slider shows the cell's x {fe}:\n{loaded}"
    );
    s.keys(&["Escape"]);
    s.wait("the map closed", 30, |t| t.contains("x(τ)"));
    s.keys(&["q"]);
    let (code, after) = s.exit_code();
    assert_eq!(code, 0, "{after}");
    s.assert_restored("quit after the mouse");
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn no_mouse_leaves_the_mouse_to_the_terminal() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session_sized("no-mouse", config.path(), 80, 24);
    s.launch("", "tui --no-mouse");
    assert_eq!(s.mouse_flags(), "00000", "tui --no-mouse");
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);
    s.type_text("clear");
    s.keys(&["Enter"]);
    s.wait("a clear screen", 30, |t| !t.contains("EXIT-CODE=0"));
    s.launch("GEARSCOPE_NO_MOUSE=1", "");
    assert_eq!(s.mouse_flags(), "00000", "GEARSCOPE_NO_MOUSE=1");
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);
}

#[test]
#[ignore = "needs tmux (apt-get install tmux); .ci/run runs it"]
fn c_continues_the_current_orbit_in_the_background_and_esc_stops_it() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let s = session("continue", config.path());
    s.launch("", "");
    // Focus the error amplitude; c opens its bifurcation view and continues
    // the default point's period-1 orbit both ways.
    s.keys(&["j", "c"]);
    s.wait("the continuation running", 60, |t| {
        t.contains("continuing ")
    });
    // The explorer stays responsive: a slider step is answered meanwhile.
    s.keys(&["l"]);
    s.wait("the stepped value", 60, |t| {
        t.contains("now 0.045") && t.contains("continuing ")
    });
    // The starting branch's period doubling (at fe ≈ 0.048) streams into the list.
    s.wait("the PD in the list", 180, |t| t.contains("PD 0.048"));
    // Esc stops the continuation first (the branches stay), then closes the view.
    s.keys(&["Escape"]);
    let t = s.wait("the continuation stopped", 30, |t| {
        t.contains("continuation cancelled") && !t.contains("continuing ")
    });
    assert!(t.contains("bifurcation") && t.contains("PD 0.048"), "{t}");
    s.keys(&["Escape"]);
    s.wait("the charts", 30, |t| t.contains("x(τ)"));
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);
}

/// The character rows of column `x` of `screen`'s rows `y0..y1` that are not blank.
fn lit_rows(screen: &str, x: usize, y0: usize, y1: usize) -> usize {
    screen
        .lines()
        .skip(y0)
        .take(y1 - y0)
        .filter(|l| l.chars().nth(x).is_some_and(|c| c != ' '))
        .count()
}

/// The permission bits of a file.
fn mode(path: &std::path::Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path).unwrap().permissions().mode() & 0o777
}

/// A lecture at 80×24: the built-in lesson walked with `n` (each step's
/// title and the start of its text on screen), the f_e bifurcation zoomed
/// between two period doublings (period-4 and period-8 resolved on the
/// zoomed diagram and at the cursor), and the view exported as SVG, PNG,
/// CSV and TOML under umask 022: each exists, parses, and has mode 0644.
#[test]
#[ignore = "a real terminal for a minute or more: run by .ci/run with --include-ignored"]
fn a_lecture_walks_the_lesson_zooms_the_cascade_and_exports_at_80x24() {
    require_tmux();
    let config = tempfile::tempdir().unwrap();
    let export = tempfile::tempdir().unwrap();
    let s = session_sized("lecture", config.path(), 80, 24);
    let env = format!(
        "umask 022; GEARSCOPE_EXPORT_DIR='{}'",
        export.path().display()
    );
    s.launch(&env, "tui --lesson linear-to-chaos");
    let lesson = gearscope::lesson::Lesson::builtin("linear-to-chaos").unwrap();
    let n = lesson.steps.len();
    for (i, step) in lesson.steps.iter().enumerate() {
        let counter = format!("({}/{n})", i + 1);
        // The panel's title may be cut at 80 columns: its first words and
        // the counter, then the first words of the text.
        let title: String = step.title.chars().take(12).collect();
        let words: Vec<&str> = step.text.split_whitespace().take(3).collect();
        let start = words.join(" ");
        s.wait(&format!("step {}", i + 1), 60, |t| {
            t.contains(&counter) && t.contains(&title) && t.contains(&start)
        });
        if i + 1 < n {
            s.keys(&["n"]);
        }
    }
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);

    // The cascade: f_e swept over its explore range, then zoomed twice
    // around 0.1216 (the 4 → 8 doubling) into a window of 1/16 the range.
    let s = session_sized("zoom", config.path(), 80, 24);
    s.launch(&env, "");
    s.keys(&["j", "e", "C-u"]);
    s.type_text("0.1216");
    s.keys(&["Enter"]);
    s.wait("f_e set", 60, |t| {
        slider_value(t, "error ampl. fe") == "0.1216"
    });
    // A finished sweep shows its legend (■P …) where the gauge was.
    let done = |t: &str| t.contains("■P") && !t.contains("sweeping");
    s.keys(&["b"]);
    s.wait("the sweep", 120, done);
    s.keys(&["z"]);
    // The x axis names each window's ends: 0.0841–0.1591, then 0.1122–0.1309.
    s.wait("the first zoom", 120, |t| t.contains("0.0841") && done(t));
    s.keys(&["z"]);
    let screen = s.wait("the second zoom", 120, |t| t.contains("0.1122") && done(t));
    // The diagram spans 0.1122–0.1309 with the cursor's label in the middle:
    // period-4 left of it, period-8 right of it; count the lit rows of two columns.
    let (x_now, y_axis) = find(&screen, "now 0.1216").expect("the cursor's label");
    let right_edge = screen.lines().nth(y_axis).unwrap().chars().count() - 2;
    // 8 columns are about 0.0043 at 80 columns: 0.117 (period-4), 0.126 (period-8).
    let left = x_now.saturating_sub(8);
    let right = (x_now + 8).min(right_edge);
    let (p4, p8) = (
        lit_rows(&screen, left, 2, y_axis - 1),
        lit_rows(&screen, right, 2, y_axis - 1),
    );
    assert!(
        p4 >= 4 && p8 > p4,
        "period-4 then period-8 columns: {p4}, {p8} rows\n{screen}"
    );
    for (v, want) in [("0.118", "PERIOD-4"), ("0.125", "PERIOD-8")] {
        s.keys(&["e", "C-u"]);
        s.type_text(v);
        s.keys(&["Enter"]);
        s.wait(want, 60, |t| t.contains(want) && t.contains("done in"));
    }

    // Export the zoomed diagram.
    s.keys(&["E"]);
    let screen = s.wait("the export", 120, |t| t.contains("exported to"));
    let dirs: Vec<_> = std::fs::read_dir(export.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(dirs.len(), 1, "one export folder: {dirs:?}\n{screen}");
    let dir = &dirs[0];
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.starts_with("default-20"), "{name}");
    let mut files = vec!["bifurcation.svg", "bifurcation.csv", "preset.toml"];
    if cfg!(feature = "png") {
        files.push("bifurcation.png");
    }
    for file in files {
        let path = dir.join(file);
        assert!(
            path.is_file(),
            "{file} missing in {}\n{screen}",
            dir.display()
        );
        assert_eq!(mode(&path), 0o644, "{file}: mode {:o}", mode(&path));
    }
    #[cfg(feature = "png")]
    {
        let png = std::fs::read(dir.join("bifurcation.png")).unwrap();
        let p = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        let dark = p
            .pixels()
            .iter()
            .filter(|c| c.alpha() > 200 && u32::from(c.red()) + u32::from(c.green()) < 160)
            .count();
        assert!(
            p.width() >= 960 && dark > 1000,
            "{}×{}, {dark} dark px",
            p.width(),
            p.height()
        );
    }
    let svg = std::fs::read_to_string(dir.join("bifurcation.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "not an SVG"
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    let mut rows = csv::Reader::from_path(dir.join("bifurcation.csv")).unwrap();
    let header = rows.headers().unwrap().clone();
    assert_eq!(
        header.iter().collect::<Vec<_>>(),
        ["direction", "value", "regime", "period", "poincare_x"]
    );
    let mut periods = std::collections::BTreeSet::new();
    for r in rows.records() {
        let r = r.unwrap();
        let v: f64 = r[1].parse().unwrap();
        assert!((0.1121..=0.1310).contains(&v), "value {v} outside the zoom");
        if let Ok(p) = r[3].parse::<usize>() {
            periods.insert(p);
        }
    }
    assert!(periods.contains(&4) && periods.contains(&8), "{periods:?}");
    let preset = gearscope::preset::Preset::from_file(&dir.join("preset.toml")).unwrap();
    assert_eq!(preset.operating.error_amplitude, 0.125);
    s.keys(&["q"]);
    assert_eq!(s.exit_code().0, 0);
}
