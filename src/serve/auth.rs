//! Who may join: the public keys of `--authorized-keys` (and of
//! `--teacher-keys`, who join as the lecturer), or anyone with `--open`
//! (with the shared password of `--password-file` when given); and the
//! per-address limit of failed attempts.
//!
//! Conventions: keys are compared by their key data (algorithm and public
//! bytes; comments and options of the authorized_keys line are ignored). An
//! address that fails [`MAX_FAILURES`] times within [`FAILURE_WINDOW`] is
//! refused at connect until the window has passed since its last failure.

use std::collections::HashMap;
use std::net::IpAddr;
use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use russh::keys::PublicKey;
use russh::keys::ssh_key::AuthorizedKeys;

/// Failed attempts an address may make within [`FAILURE_WINDOW`].
pub const MAX_FAILURES: usize = 10;
/// The window of the failure count.
pub const FAILURE_WINDOW: Duration = Duration::from_secs(60);
/// The longest shared password read from `--password-file`.
const MAX_PASSWORD: usize = 1024;

/// How clients are let in.
#[derive(Debug)]
pub enum Access {
    /// Only these keys (students), beside the teachers'.
    Keys(Vec<PublicKey>),
    /// Anyone; with this password when set.
    Open(Option<String>),
}

/// The read `--authorized-keys`, `--open`, `--password-file` and `--teacher-keys`.
#[derive(Debug)]
pub struct Policy {
    /// How students are let in.
    pub access: Access,
    /// The lecturers' keys.
    pub teachers: Vec<PublicKey>,
}

/// The keys of an OpenSSH `authorized_keys` file; `flag` names the option.
pub fn read_keys(flag: &str, path: &Path) -> anyhow::Result<Vec<PublicKey>> {
    let entries = AuthorizedKeys::read_file(path)
        .with_context(|| format!("{flag} {}: not an authorized_keys file", path.display()))?;
    Ok(entries
        .into_iter()
        .map(|e| e.public_key().clone())
        .collect())
}

/// The shared password: the first line of `path`, not empty.
pub fn read_password(path: &Path) -> anyhow::Result<String> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("--password-file {}", path.display()))?;
    let line = text.lines().next().unwrap_or("").to_string();
    if line.is_empty() || line.len() > MAX_PASSWORD {
        bail!(
            "--password-file {}: the first line must hold the password (1 to {MAX_PASSWORD} bytes)",
            path.display()
        );
    }
    Ok(line)
}

impl Policy {
    /// Whether `key` is a lecturer's.
    pub fn is_teacher(&self, key: &PublicKey) -> bool {
        listed(&self.teachers, key)
    }

    /// Whether `key` may join (a student's or a lecturer's; any key when
    /// open without a password).
    pub fn key_allowed(&self, key: &PublicKey) -> bool {
        self.is_teacher(key)
            || match &self.access {
                Access::Keys(keys) => listed(keys, key),
                Access::Open(password) => password.is_none(),
            }
    }

    /// Whether `password` opens the server.
    pub fn password_allowed(&self, password: &str) -> bool {
        match &self.access {
            Access::Open(Some(p)) => constant_time_eq(p.as_bytes(), password.as_bytes()),
            _ => false,
        }
    }

    /// Whether anyone may join without any credential.
    pub fn open_without_password(&self) -> bool {
        matches!(self.access, Access::Open(None))
    }
}

fn listed(keys: &[PublicKey], key: &PublicKey) -> bool {
    keys.iter().any(|k| k.key_data() == key.key_data())
}

/// Equal bytes, in a time that does not depend on where they differ.
fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    let mut diff = a.len() ^ b.len();
    for i in 0..a.len().max(b.len()) {
        let x = a.get(i).copied().unwrap_or(0);
        let y = b.get(i).copied().unwrap_or(0);
        diff |= usize::from(x ^ y);
    }
    diff == 0
}

/// Failed attempts per address.
#[derive(Debug, Default)]
pub struct Failures {
    by_addr: Mutex<HashMap<IpAddr, Vec<Instant>>>,
}

impl Failures {
    /// Count a failure of `addr` now.
    pub fn record(&self, addr: IpAddr) {
        self.record_at(addr, Instant::now());
    }

    /// Whether `addr` is refused now.
    pub fn blocked(&self, addr: IpAddr) -> bool {
        self.blocked_at(addr, Instant::now())
    }

    fn record_at(&self, addr: IpAddr, now: Instant) {
        let mut map = self.by_addr.lock().unwrap_or_else(|e| e.into_inner());
        // Forget addresses whose window has passed (the map stays small).
        map.retain(|_, t| {
            t.last()
                .is_some_and(|l| now.duration_since(*l) < FAILURE_WINDOW)
        });
        let times = map.entry(addr).or_default();
        times.retain(|t| now.duration_since(*t) < FAILURE_WINDOW);
        if times.len() < MAX_FAILURES {
            times.push(now);
        } else {
            // Keep the count at the limit, the window from the last failure.
            times.remove(0);
            times.push(now);
        }
    }

    fn blocked_at(&self, addr: IpAddr, now: Instant) -> bool {
        let map = self.by_addr.lock().unwrap_or_else(|e| e.into_inner());
        map.get(&addr).is_some_and(|t| {
            t.len() >= MAX_FAILURES
                && t.last()
                    .is_some_and(|l| now.duration_since(*l) < FAILURE_WINDOW)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use russh::keys::PrivateKey;
    use russh::keys::ssh_key::private::Ed25519Keypair;

    /// A student's public key, as its authorized_keys line.
    fn alice() -> String {
        let key = PrivateKey::from(Ed25519Keypair::from_seed(&[7; 32]));
        format!("{} alice", key.public_key().to_openssh().unwrap())
    }

    #[test]
    fn keys_are_matched_by_their_data_not_their_comment() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("authorized_keys");
        std::fs::write(&path, format!("# class\n{}\n", alice())).unwrap();
        let keys = read_keys("--authorized-keys", &path).unwrap();
        assert_eq!(keys.len(), 1);
        let policy = Policy {
            access: Access::Keys(keys),
            teachers: vec![],
        };
        let mut other_comment = PublicKey::from_openssh(&alice()).unwrap();
        other_comment.set_comment("someone else");
        assert!(policy.key_allowed(&other_comment));
        assert!(!policy.is_teacher(&other_comment));
        assert!(!policy.password_allowed(""));
        std::fs::write(&path, "ssh-ed25519 nonsense\n").unwrap();
        let e = read_keys("--authorized-keys", &path)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("--authorized-keys ") && e.contains("authorized_keys"),
            "{e}"
        );
    }

    #[test]
    fn open_with_a_password_takes_that_password_only() {
        let policy = Policy {
            access: Access::Open(Some("gears".into())),
            teachers: vec![],
        };
        assert!(policy.password_allowed("gears"));
        assert!(!policy.password_allowed("gear"));
        assert!(!policy.password_allowed("gearsx"));
        assert!(!policy.key_allowed(&PublicKey::from_openssh(&alice()).unwrap()));
        assert!(!policy.open_without_password());
    }

    #[test]
    fn an_address_is_blocked_after_the_limit_until_the_window_passes() {
        let f = Failures::default();
        let a: IpAddr = "127.0.0.2".parse().unwrap();
        let b: IpAddr = "127.0.0.3".parse().unwrap();
        let t0 = Instant::now();
        for i in 0..MAX_FAILURES {
            assert!(!f.blocked_at(a, t0), "blocked after {i}");
            f.record_at(a, t0);
        }
        assert!(f.blocked_at(a, t0));
        assert!(!f.blocked_at(b, t0), "another address is not");
        assert!(f.blocked_at(a, t0 + FAILURE_WINDOW - Duration::from_secs(1)));
        assert!(!f.blocked_at(a, t0 + FAILURE_WINDOW));
    }
}
