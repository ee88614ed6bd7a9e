//! Token ratio and critical-event coverage of T_sem over flight logs:
//! `cargo run -p srdrone-eval --example tsem_report -- LOG…` (prints the
//! worst flights, then the largest ratio and the missing events).

fn main() {
    let mut rows = Vec::new();
    let (mut events, mut missing) = (0usize, 0usize);
    let show = std::env::var("SHOW").ok();
    for p in std::env::args().skip(1) {
        let log = match srdrone_msg::FlightLog::read_file(std::path::Path::new(&p)) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("{p}: {e}");
                std::process::exit(2);
            }
        };
        let trace = srdrone_eval::Trace::from_log(&log);
        let sem = srdrone_eval::cmsr::narrate(&trace, &log);
        let r = srdrone_eval::tokens::token_report(&log, &trace, &sem);
        events += srdrone_eval::critical::critical_events(&log).len();
        let m = srdrone_eval::critical::missing_events(&log, &sem);
        for e in &m {
            eprintln!("MISSING {p}: {e:?}");
        }
        missing += m.len();
        if show.as_deref().is_some_and(|s| p.contains(s)) {
            print!("{}", sem.text());
        }
        rows.push((r.t_sem_percent_of_raw(), r.t_sem, r.raw, p));
    }
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (pct, t, raw, p) in rows.iter().take(12) {
        println!("{pct:6.2}% {t:6} {raw:8} {p}");
    }
    println!(
        "flights {} max {:.2}% events {events} missing {missing}",
        rows.len(),
        rows.first().map_or(0.0, |r| r.0)
    );
}
