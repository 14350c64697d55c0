//! The build script of every FMU library (pendubot-fmu, cartpole-fmu, controller-fmu name it in their
//! Cargo.toml), kept once here.

fn main() {
    // The library stays mapped after the host's dlclose: Rust's standard library registers
    // thread-exit destructors (for example behind std::thread::current, which panics and some
    // crates touch), and a host thread that outlives the unloaded library would otherwise run
    // them from unmapped memory at exit.
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
