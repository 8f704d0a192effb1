//! The `fq` binary: parse the command line, run, map the outcome to an exit code.

/// mimalloc for the binary: a point allocates small matrices, vectors and report strings
/// by the hundred, and glibc's malloc and free were 9 % of a box-wing point's time
/// (perf); with mimalloc a point takes 6-9 % less (box wing, 737, f16). The library
/// leaves the allocator to its users.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    // Die quietly on a closed pipe (`fq assess … | head`), as command-line tools do,
    // instead of panicking in println!.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    std::process::exit(fq::cli::main_with_args(std::env::args_os()));
}
