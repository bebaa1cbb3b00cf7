//! Test scratch directories, shared by the test crates (`#[path]`-included).

/// A test's scratch directory under cargo's target/tmp (never the system /tmp), empty at the
/// start and removed when the test ends (kept only when it fails, for a look).
pub struct Scratch(std::path::PathBuf);

impl Scratch {
    /// `target/tmp/<name>-<pid>`, fresh.
    pub fn new(name: &str) -> Self {
        let d = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("scratch dir");
        Scratch(d)
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
