//! `hcs`: the HCS Explorer binary. See the crate `hcs` (src/lib.rs) for the pieces.
#![forbid(unsafe_code)]

fn main() -> std::process::ExitCode {
    hcs::run()
}
