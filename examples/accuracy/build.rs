//! Stamps the report with the crate's source state (commit, and whether
//! `src/` has uncommitted changes), since the report measures whatever the
//! working tree holds.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir("../..")
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-changed=../../src");
    println!("cargo:rerun-if-changed=../../.git/HEAD");
    let head = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = git(&["status", "--porcelain", "--", "src"]).is_some_and(|s| !s.is_empty());
    let state = if dirty {
        format!("{head} with uncommitted changes in src/")
    } else {
        head
    };
    println!("cargo:rustc-env=FORMFACTOR_SOURCE={state}");
}
