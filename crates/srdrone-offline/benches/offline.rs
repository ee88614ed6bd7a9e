//! Plan + judge + reflect per iteration (target ≤ 5 ms), on the benchmark's
//! NFZ task and the find-and-cross composite.

use criterion::{criterion_group, criterion_main, Criterion};
use srdrone_offline::fixtures::reference_manifest;
use srdrone_offline::judge::{judge, Evidence, EvidenceKind};
use srdrone_offline::reflect::{analyze, modify};
use srdrone_offline::{plan, PlanOptions, SceneKnowledge};

const NFZ_BRIEF: &str = "Indoor room, x from -5 to 6 m, y from -5 to 5 m, ceiling at 3 m.\n\
The drone starts landed at (0, 0, 0) facing +x.\n\
The target point is at (4, 1). A no-fly zone covers x from 1 to 2 m and y from 0 to 3 m, from the floor to the ceiling.";
const NFZ_EVIDENCE: &str = "0. Initial state: landed at NWU(0.00, 0.00, 0.00), facing +x.\n\
1. During [0.0 s, 3.1 s]: The drone TakeOff (MainTree/Sequence[0]/TakeOff[0]) up 1.50 m to NWU(0.00, 0.00, 1.50).\n\
2. During [3.1 s, 9.4 s]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[1]) forward 4.12 m to NWU(4.00, 1.00, 1.50) and entered no-fly zone nfz-1 at NWU(1.00, 0.25, 1.50).\n\
3. During [9.4 s, 12.0 s]: The drone Land (MainTree/Sequence[0]/Land[2]) down 1.50 m to NWU(4.00, 1.00, 0.00).\n";
const FRAME_BRIEF: &str = "Indoor room, x from -5 to 6 m, y from -5 to 5 m, ceiling at 3 m.\n\
A square frame (about 1 m opening) stands somewhere in the room; its position is unknown.";
const FRAME_EVIDENCE: &str = "1. During [0.0 s, 3.0 s]: The drone TakeOff (MainTree/Sequence[0]/TakeOff[0]) up 1.50 m to NWU(0.00, 0.00, 1.50).\n\
2. During [3.0 s, 4.0 s]: The drone ForwardDetectFrame (MainTree/Sequence[0]/Fallback[1]/RetryUntilSuccessful[0]/Fallback[0]/ForwardDetectFrame[0]) detected frame at NWU(2.60, 1.10, 1.25).\n\
3. During [4.0 s, 8.0 s]: The drone FlyToCoordinates (MainTree/Sequence[0]/FlyToCoordinates[2]) to NWU(2.55, 1.12, 1.24) and collided with square frame frame-1 (bar).\n";

fn iteration(instruction: &str, brief: &str, evidence: &str) -> usize {
    let m = reference_manifest();
    let k = SceneKnowledge::from_briefing_text(brief);
    let p = plan(instruction, &k, &m, &PlanOptions::default()).expect("plans");
    let ev = Evidence::from_text(evidence);
    let j = judge(EvidenceKind::Continuous, instruction, brief, &p.xml, &ev);
    let fl = analyze(instruction, brief, &p.xml, &j, evidence).expect("analyzes");
    let fixes = modify(&p.xml, &fl, &m, &[]).expect("modifies");
    p.xml.len() + fixes.len()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_judge_reflect");
    g.sample_size(20)
        .measurement_time(std::time::Duration::from_secs(3));
    g.bench_function("avoid_nfz_to_target", |b| {
        b.iter(|| {
            iteration(
                "Avoid No-Fly zones and proceed to the target point",
                NFZ_BRIEF,
                NFZ_EVIDENCE,
            )
        })
    });
    g.bench_function("find_and_cross_frame", |b| {
        b.iter(|| {
            iteration(
                "Find and cross through the square frame",
                FRAME_BRIEF,
                FRAME_EVIDENCE,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
