use srdrone_msg::{ActionStatus, CameraId, Observation, Vec3};
use srdrone_reason::{Scripted, ScriptedReasoner, Verdict};

use super::*;
use crate::oracle::testutil::*;

const XML: &str = r#"<root BTCPP_format="4"><BehaviorTree ID="MainTree"><Sequence>
<TakeOff takeoff_target="0;0;1"/><ForwardDetect2D classtype="balloon"/><Land/></Sequence></BehaviorTree></root>"#;

fn flight() -> FlightLog {
    let mut l = log(vec![]);
    l.header.plan_xml = XML.into();
    l.header.briefing.text = "A balloon is somewhere.".into();
    fly(&mut l, &[[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]], 1.0);
    let t1 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        0,
        t1,
        "MainTree/Sequence[0]/TakeOff[0]",
        "TakeOff",
        ActionStatus::Success,
    );
    fly(&mut l, &[[0.0, 0.0, 1.0]], 1.0);
    let t2 = l.telemetry.last().unwrap().t_us;
    let i = action(
        &mut l,
        t1,
        t2,
        "MainTree/Sequence[0]/ForwardDetect2D[1]",
        "ForwardDetect2D",
        ActionStatus::Success,
    );
    l.actions[i].observations.push(Observation {
        camera: CameraId::Forward,
        class_name: "balloon".into(),
        position: Vec3::new(2.0, 0.5, 1.0),
        score: 0.8,
    });
    fly(&mut l, &[[0.0, 0.0, 0.0]], 1.0);
    let t3 = l.telemetry.last().unwrap().t_us;
    action(
        &mut l,
        t2,
        t3,
        "MainTree/Sequence[0]/Land[2]",
        "Land",
        ActionStatus::Success,
    );
    end(&mut l);
    l
}

#[test]
fn each_evaluator_builds_its_own_evidence() {
    let l = flight();
    let c = evaluator(EvaluatorKind::Continuous).build(&l);
    let f = evaluator(EvaluatorKind::FinalState).build(&l);
    let r = evaluator(EvaluatorKind::RawStream).build(&l);
    for req in [&c, &f, &r] {
        assert_eq!(req.instruction, "test");
        assert_eq!(req.tree_xml, XML);
        assert_eq!(req.node_paths.len(), 4);
        assert!(req.briefing.starts_with("A balloon is somewhere."));
    }
    assert_eq!(c.evaluator, EvaluatorKind::Continuous);
    assert!(
        c.evidence.contains("1. During [0, 1 s]: TakeOff"),
        "{}",
        c.evidence
    );
    assert!(
        c.evidence
            .contains("ForwardDetect2D: the drone detected new balloon#1 at (2, 0.5, 1)"),
        "{}",
        c.evidence
    );
    assert!(
        f.evidence.starts_with("Final state at t="),
        "{}",
        f.evidence
    );
    assert!(f.evidence.contains("on the ground"));
    assert!(
        f.evidence.contains(
            "Last observation: ForwardDetect2D reported a balloon at NWU(2.00, 0.50, 1.00)"
        ),
        "{}",
        f.evidence
    );
    assert!(
        !f.evidence.contains("TakeOff"),
        "final state must not see the process"
    );
    assert!(
        r.evidence
            .starts_with("i,t_s,node,status,x,y,z,yaw_deg,observations\n0,"),
        "{}",
        r.evidence
    );
    assert!(
        r.evidence.contains("ForwardDetect2D,success"),
        "{}",
        r.evidence
    );
    assert!(
        !r.evidence.contains("During"),
        "raw stream must not carry semantics"
    );
}

#[test]
fn evaluate_drops_unknown_failing_nodes() {
    let l = flight();
    let verdict = |node: &str| Verdict {
        success: false,
        explanation: "x".into(),
        failing_node: Some(node.into()),
        layer: None,
        confidence: 0.5,
        evidence_line: None,
    };
    let reasoner = ScriptedReasoner::new([
        Scripted::Judge(verdict("MainTree/Sequence[0]/Land[2]")),
        Scripted::Judge(verdict("MainTree/Sequence[0]/Nope[9]")),
    ]);
    let e = evaluator(EvaluatorKind::Continuous);
    let a = e.evaluate(&l, &reasoner).unwrap();
    assert_eq!(
        a.verdict.failing_node.as_deref(),
        Some("MainTree/Sequence[0]/Land[2]")
    );
    assert!(a.evidence_tokens > 20);
    let b = e.evaluate(&l, &reasoner).unwrap();
    assert_eq!(b.verdict.failing_node, None);
}

#[test]
fn kind_names() {
    for k in [
        EvaluatorKind::Continuous,
        EvaluatorKind::FinalState,
        EvaluatorKind::RawStream,
    ] {
        assert_eq!(parse_kind(kind_name(k)), Some(k));
    }
    assert_eq!(parse_kind("final_state"), Some(EvaluatorKind::FinalState));
    assert_eq!(parse_kind("nope"), None);
}
