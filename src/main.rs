//! The `quadgait` binary: everything is in the library; see `quadgait::cli`.

fn main() -> std::process::ExitCode {
    quadgait::cli::main()
}
