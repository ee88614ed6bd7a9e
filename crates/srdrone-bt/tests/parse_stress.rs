//! Stable stand-in for the fuzzers: random mutations of a seed corpus run
//! through the same property as `fuzz/fuzz_targets/load_validate.rs`
//! (`srdrone_bt::validate::fuzz::check_load_validate`).
//!
//! By default a quick run (a few thousand inputs). For a long run:
//! `BT_STRESS_SECS=600 cargo test -p srdrone-bt --release --test parse_stress -- --nocapture`.

use std::time::{Duration, Instant};

use srdrone_bt::manifest::Manifest;
use srdrone_bt::validate::fuzz::check_load_validate;

const SEEDS: &[&str] = &[
    r#"<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main"><Sequence><!-- c --><Script code="x := 1"/><RetryUntilSuccessful num_attempts="3"><AlwaysFailure _onFailure="x += 1"/></RetryUntilSuccessful><SubTree ID="Sub" _autoremap="true" a="{b}"/></Sequence></BehaviorTree><BehaviorTree ID="Sub"><Fallback><Action ID="Fly" to="1;2;3"/><Inverter><AlwaysSuccess/></Inverter></Fallback></BehaviorTree><TreeNodesModel><Action ID="Fly"><input_port name="to" type="Position3D" format="x;y;z" range="-5;5"/></Action><SubTree ID="Sub"><input_port name="a"/></SubTree></TreeNodesModel></root>"#,
    r#"<root BTCPP_format="3"><BehaviorTree ID="A"><SequenceStar><Parallel success_threshold="1"><SubTreePlus ID="A" __autoremap="1"/><SubTree ID="B" k="v"/></Parallel></SequenceStar></BehaviorTree><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>"#,
    r#"<root><BehaviorTree><IfThenElse><ScriptCondition code="a &lt; 3"/><Sleep msec="10"/><Switch2 variable="{v}" case_1="1" case_2="2"><A/><B/><C/></Switch2></IfThenElse></BehaviorTree></root>"#,
    r#"<root BTCPP_format="4"><include path="x.xml"/><BehaviorTree ID="T"><Decorator ID="Repeat" num_cycles="-1"><Condition ID="Ok" v="&#10;&#9;&amp;&quot;"/></Decorator></BehaviorTree></root>"#,
];

const SNIPPETS: &[&str] = &[
    "<",
    ">",
    "/>",
    "</",
    "<Sequence>",
    "</Sequence>",
    "<Inverter>",
    "<AlwaysSuccess/>",
    "<SubTree ID=\"Main\"/>",
    "<BehaviorTree ID=\"X\">",
    "</BehaviorTree>",
    " name=\"n\"",
    " ID=\"Q\"",
    "=\"",
    "\"",
    "&amp;",
    "&#0;",
    "<!--",
    "-->",
    "{",
    "}",
    "{=}",
    ";",
    "<TreeNodesModel>",
    "</TreeNodesModel>",
    "<include path=\"a\"/>",
    "\u{0}",
    "é",
    "BTCPP_format",
];

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(v.len() + 1);
        match rng.below(6) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] = rng.next() as u8;
            }
            1 => {
                let s = SNIPPETS[rng.below(SNIPPETS.len())].as_bytes();
                v.splice(at..at, s.iter().copied());
            }
            2 if !v.is_empty() => {
                let end = (at + rng.below(16)).min(v.len());
                v.drain(at.min(end)..end);
            }
            3 if !v.is_empty() => {
                let a = rng.below(v.len());
                let b = (a + rng.below(64)).min(v.len());
                let chunk: Vec<u8> = v[a..b].to_vec();
                v.splice(at..at, chunk);
            }
            4 => {
                let other = SEEDS[rng.below(SEEDS.len())].as_bytes();
                let a = rng.below(other.len());
                let b = (a + rng.below(80)).min(other.len());
                v.splice(at..at, other[a..b].iter().copied());
            }
            _ => {}
        }
    }
    v.truncate(64 * 1024);
    v
}

fn manifest() -> Manifest {
    // Validation with the document's own models and no built-ins: the
    // property is about never panicking, not about the verdict.
    Manifest::default()
}

#[test]
fn random_mutations_never_panic() {
    let secs: u64 = std::env::var("BT_STRESS_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let budget = if secs > 0 {
        Duration::from_secs(secs)
    } else {
        Duration::ZERO
    };
    let min_iters = if secs > 0 { 0 } else { 3000 };
    let m = manifest();
    let mut rng = Rng(0x5eed_1234_abcd_ef01);
    let mut corpus: Vec<Vec<u8>> = SEEDS.iter().map(|s| s.as_bytes().to_vec()).collect();
    let start = Instant::now();
    let mut n = 0u64;
    let mut parsed = 0u64;
    while n < min_iters || start.elapsed() < budget {
        let base = corpus[rng.below(corpus.len())].clone();
        let input = mutate(&mut rng, &base);
        check_load_validate(&input, &m);
        if srdrone_bt::parse::parse_str(&String::from_utf8_lossy(&input)).is_ok() {
            parsed += 1;
            if corpus.len() < 512 {
                corpus.push(input);
            }
        }
        n += 1;
    }
    eprintln!(
        "parse_stress: {n} inputs ({parsed} parsed) in {:.1?}",
        start.elapsed()
    );
    assert!(parsed > 0);
}
