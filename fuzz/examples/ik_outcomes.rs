//! How the `ik_solve` inputs of a directory end: `cargo run --release --example ik_outcomes -- DIR`.

use kin_fuzz::checks::Outcome;

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "corpus/ik_solve".into());
    let (mut solved, mut not_converged, mut refused, mut short) = (0, 0, 0, 0);
    for entry in std::fs::read_dir(&dir).expect("a directory") {
        let data = std::fs::read(entry.expect("an entry").path()).expect("a file");
        match kin_fuzz::ik_solve::outcome(&data) {
            Some(Outcome::Solved) => solved += 1,
            Some(Outcome::NotConverged) => not_converged += 1,
            Some(Outcome::Refused) => refused += 1,
            None => short += 1,
        }
    }
    println!("{dir}: solved {solved}, not converged {not_converged}, refused {refused}, too short {short}");
}
