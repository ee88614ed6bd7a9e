//! Writes the pictures of a simulated demo flight:
//! `cargo run -p srdrone-viz --example demo_pictures -- OUT_DIR`.

#[path = "../tests/support/mod.rs"]
mod demo_log;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "target/viz-demo".into());
    for (stem, crash) in [("landed", false), ("crashed", true)] {
        let log = demo_log::demo_log(crash);
        let t = std::time::Instant::now();
        let p =
            srdrone_viz::write_pictures(&log, std::path::Path::new(&dir), stem).expect("pictures");
        eprintln!(
            "{stem}: four pictures in {:.1} ms",
            t.elapsed().as_secs_f64() * 1e3
        );
        println!(
            "{}\n{}\n{}\n{}",
            p.top_svg.display(),
            p.top_png.display(),
            p.side_svg.display(),
            p.side_png.display()
        );
    }
}
