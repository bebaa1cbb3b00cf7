//! Study benchmark: the bundled 8-run remask study (`assets/studies/remask-monte-carlo.toml`)
//! flown, recorded and scored with one job and with two (criterion). The ratio of the medians
//! is the parallel speed-up; run with `cargo bench --bench study`.

use criterion::Criterion;
use rotorsim::io::config::ConfigSource;
use rotorsim::study::{Study, run_study, summary_csv};
use std::time::Duration;

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rotorsim::study::BUNDLED);
    let study = Study::load(&path).expect("bundled study");
    let config = ConfigSource::bundled();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("rotorsim-bench-study-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let runs = study.file.study.runs;
    let mut c = Criterion::default()
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(10))
        .sample_size(10)
        .configure_from_args();
    let mut summaries = Vec::new();
    for jobs in [1, 2] {
        c.bench_function(&format!("study_{runs}_remask_runs_jobs_{jobs}"), |b| {
            b.iter(|| {
                let r =
                    run_study(&study, &config, runs, &dir, jobs, true, &|_, _| {}).expect("study");
                assert!(r.iter().all(|r| r.outcome.is_ok()));
                r
            })
        });
        let r = run_study(&study, &config, runs, &dir, jobs, true, &|_, _| {}).expect("study");
        summaries.push(summary_csv(&study, &r).expect("summary"));
    }
    assert_eq!(summaries[0], summaries[1], "--jobs changed the results");
    let _ = std::fs::remove_dir_all(&dir);
    c.final_summary();
}
