use microjet::experiment::{estimate_work, load};
fn main() {
    let mut files: Vec<_> = std::env::args().skip(1).collect();
    if files.is_empty() {
        files = std::fs::read_dir("experiments").unwrap().map(|e| e.unwrap().path().display().to_string()).collect();
        files.sort();
    }
    for f in files {
        let t = std::time::Instant::now();
        match load(std::path::Path::new(&f)) {
            Ok(exp) => {
                let (e, refusal) = estimate_work(&exp).unwrap();
                println!("{f}: steps {:.3e} sims {:.0} samples {:.3e} bytes {:.3e} seconds {:.3} progress {} ({:.3} s to estimate twice) {:?}\n   parts {:?}\n   problems {:?}", e.steps, e.simulations, e.samples, e.bytes, e.seconds, e.progress_total, t.elapsed().as_secs_f64(), refusal, e.parts, e.problems);
            }
            Err(err) => println!("{f}: {err}"),
        }
    }
}
