//! A terminal for the end-to-end tests: one tmux session on a tmux server of
//! its own (`tmux -L NAME`), so parallel tests never share a server (one
//! test's last session ending cannot take down the server another test is
//! starting a session on). Dropping it kills the server and removes its
//! socket file.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// One tmux session running one command, on its own server.
pub struct Tmux {
    /// The session's and its server's name.
    pub name: String,
}

impl Tmux {
    /// A detached `w`×`h` session named `name` running `command` (a shell
    /// command line); fails the test when tmux cannot start it.
    pub fn open(name: String, w: usize, h: usize, command: &str) -> Tmux {
        let t = Tmux { name };
        let (ws, hs) = (w.to_string(), h.to_string());
        let out = Command::new("tmux")
            .args(["-L", &t.name, "new-session", "-d", "-s", &t.name])
            .args(["-x", &ws, "-y", &hs, command])
            .output()
            .expect("run tmux");
        assert!(
            out.status.success(),
            "tmux new-session: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        t
    }

    /// `tmux ARGS` on this session's server; its stdout.
    pub fn tmux(&self, args: &[&str]) -> String {
        let out = Command::new("tmux")
            .args(["-L", &self.name])
            .args(args)
            .output()
            .expect("run tmux");
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Press keys (tmux key names: `Enter`, `Left`, `C-c`, or text).
    pub fn keys(&self, keys: &[&str]) {
        for k in keys {
            self.tmux(&["send-keys", "-t", &self.name, k]);
        }
    }

    /// Type `text` literally.
    pub fn type_text(&self, text: &str) {
        self.tmux(&["send-keys", "-t", &self.name, "-l", text]);
    }

    /// The visible screen.
    pub fn screen(&self) -> String {
        self.tmux(&["capture-pane", "-p", "-t", &self.name])
    }

    /// Resize the window to `w`×`h`.
    pub fn resize(&self, w: usize, h: usize) {
        let (w, h) = (w.to_string(), h.to_string());
        self.tmux(&["resize-window", "-t", &self.name, "-x", &w, "-y", &h]);
    }

    /// A tmux format of the pane (`#{alternate_on}`, …), trimmed.
    pub fn format(&self, f: &str) -> String {
        self.tmux(&["display", "-p", "-t", &self.name, f])
            .trim()
            .to_string()
    }

    /// Poll the screen until `ok` holds; fails after `secs` with the screen.
    pub fn wait(&self, what: &str, secs: u64, ok: impl Fn(&str) -> bool) -> String {
        let deadline = Instant::now() + Duration::from_secs(secs);
        loop {
            let s = self.screen();
            if ok(&s) {
                return s;
            }
            assert!(
                Instant::now() < deadline,
                "timed out waiting for {what}; screen:\n{s}"
            );
            std::thread::sleep(Duration::from_millis(30));
        }
    }

    /// The server's socket file, as the server says.
    fn socket(&self) -> Option<PathBuf> {
        let path = self.format("#{socket_path}");
        (!path.is_empty()).then(|| PathBuf::from(path))
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let socket = self.socket();
        let _ = Command::new("tmux")
            .args(["-L", &self.name, "kill-server"])
            .output();
        if let Some(socket) = socket {
            let _ = std::fs::remove_file(socket);
        }
    }
}
