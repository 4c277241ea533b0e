//! Finds the MuJoCo 3.17.0 shared library that `scripts/setup.sh` installs, stops with one
//! actionable line when it is missing, and embeds its folder as the run path so that
//! `target/release/nudge` and `cargo test` binaries run with no environment variables.
//! Without the `mujoco` feature it neither looks for MuJoCo nor links anything.
use std::path::PathBuf;

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rerun-if-changed=build.rs");
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let lib_dir = std::env::var_os("MUJOCO_DYNAMIC_LINK_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest.join(".deps/lib"));
    // ONNX Runtime is loaded at run time (ort's load-dynamic); this is where to look by default.
    let ort = lib_dir.join("libonnxruntime.so.1.31.1");
    println!("cargo::rustc-env=NUDGE_DEFAULT_ORT_DYLIB={}", ort.display());
    if std::env::var_os("CARGO_FEATURE_MUJOCO").is_none() {
        return;
    }
    let mujoco = lib_dir.join("libmujoco.so.3.17.0");
    println!("cargo::rerun-if-changed={}", mujoco.display());
    // `exists` follows the symlink, so a link into a deleted .venv counts as missing.
    if !mujoco.exists() {
        println!(
            "cargo::error=MuJoCo 3.17.0 not found ({} is missing): run scripts/setup.sh",
            mujoco.display()
        );
        std::process::exit(1);
    }
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
}
