//! Runs one target's check on the given files, with a backtrace on failure:
//! `cargo run --release --example replay -- <target> <file>...` in `fuzz/`.

fn main() {
    let mut args = std::env::args().skip(1);
    let target = args.next().expect("usage: replay <target> <file>...");
    for file in args {
        let data = std::fs::read(&file).expect("a readable file");
        println!("{file}");
        kin_fuzz::check(&target, &data);
    }
}
