//! `fmu-build`: packages the generator as an FMI 2.0 Co-Simulation FMU (issue: FMU).
fn main() {
    eprintln!("usage: cargo run -p fmu-build --release -- [--out DIR]");
    eprintln!("(the FMU packager is not implemented yet)");
    std::process::exit(2);
}
