//! The ChatFly (TypeFly) planning prompt, written for drone tasks.
//!
//! Structure as in TypeFly's `main` planning prompt (`baselines.md` §4.2):
//! role, input explanation, the MiniSpec syntax, the skill catalogue
//! (high-level then low-level, one `abbr:…,name:…,args:[…],description:…`
//! line each), the scene format, the task prefixes, four guides, worked
//! examples (scene, task, response, reason), an empty error slot, and the
//! query headers `'scene description':`, `'task description':`,
//! `'response':`. The wording is srdrone's own; the examples are drone
//! tasks in the style of the training pool (never the test tasks), written
//! with full skill names and rendered with this catalogue's abbreviations.

use super::grammar::{write_program, Expr, Program, Stmt};
use super::parse::parse;
use super::skills::Catalogue;

/// The MiniSpec syntax block of the prompt.
pub const SYNTAX: &str = "\
program     ::= statement (';' statement)*
statement   ::= variable '=' expression | '?' condition '{' program '}' | integer '{' program '}' | '->' value | call
call        ::= abbr '(' [argument (',' argument)*] ')'
condition   ::= value comparator value | condition '&' condition | condition '|' condition | '!' condition
comparator  ::= '==' | '!=' | '<' | '>' | '<=' | '>='
value       ::= number | 'string' | True | False | variable | call
variable    ::= '_' integer";

/// A worked example: scene, task, response (full skill names), reason.
struct Example {
    scene: &'static str,
    task: &'static str,
    program: &'static str,
    reason: &'static str,
}

const EXAMPLES: [Example; 5] = [
    Example {
        scene: "Indoor room, x from -4 to 4 m, y from -4 to 4 m, ceiling 3 m. The drone is landed at (0, 0, 0) facing +x.",
        task: "[A] Take off to 1.2 m, fly 2 m forward, then 1 m to the right, and land.",
        program: "take_off('0;0;1.2');move_forward(2);move_right(1);land",
        reason: "Relative moves from the start heading, then land where the drone is.",
    },
    Example {
        scene: "Indoor room, x from -5 to 5 m, y from -5 to 5 m. A red balloon is somewhere in the room; its position is not given.",
        task: "[A] Find the balloon and land.",
        program: "take_off('0;0;1.0');_1=sweep('balloon');?_1==False{log('no balloon found')};land",
        reason: "The balloon may be behind the drone, so look around with the high-level sweep skill before landing.",
    },
    Example {
        scene: "Indoor room, x from -3 to 7 m, y from -4 to 4 m. A square frame (gate) stands ahead of the start, about 3 to 5 m away; its exact pose is unknown.",
        task: "[A] Fly through the frame and land behind it.",
        program: "take_off('0;0;1.3');_1=forward_detect_frame();?_1==False{_1=find_frame()};?_1!=False{_2=forward_detect_frame();fly_to_coordinates(frame_approach());fly_to_coordinates(frame_exit())};land",
        reason: "Locate the frame first; cross it along its normal through the approach and exit points, which the detector provides.",
    },
    Example {
        scene: "Indoor room, x from -5 to 6 m, y from -5 to 5 m. No-fly zone: x from 2 to 3 m, y from -1 to 2 m, floor to ceiling. Target point (5, 0).",
        task: "[A] Reach the target point without entering the no-fly zone.",
        program: "take_off('0;0;1.0');fly_to_coordinates('0;-2;1.0');fly_to_coordinates('5;-2;1.0');fly_to_coordinates('5;0;1.0');land",
        reason: "Go around the zone with a margin instead of the straight line through it.",
    },
    Example {
        scene: "Indoor room, x from -4 to 4 m, y from -3 to 3 m. A landing mark lies on the floor somewhere near x = 2 m.",
        task: "[A] Land on the landing mark.",
        program: "take_off('0;0;2.0');fly_to_coordinates('2;0;2.0');_1=down_detect_2d('landing_mark');?_1==False{fly_to_coordinates('2;1.5;2.0');_1=down_detect_2d('landing_mark')};?_1!=False{h_land()};?_1==False{land}",
        reason: "From 2 m the down camera sees a wide patch of floor; search, then land precisely on the mark.",
    },
];

fn rename(stmts: &mut [Stmt], cat: &Catalogue) {
    fn expr(e: &mut Expr, cat: &Catalogue) {
        match e {
            Expr::Call { name, args, .. } => {
                if let Some(s) = cat.get(name) {
                    *name = s.abbr.clone();
                }
                args.iter_mut().for_each(|a| expr(a, cat));
            }
            Expr::Not(a) => expr(a, cat),
            Expr::Bin(_, a, b) => {
                expr(a, cat);
                expr(b, cat);
            }
            _ => {}
        }
    }
    for s in stmts {
        match s {
            Stmt::Expr(e, _) | Stmt::Assign(_, e, _) | Stmt::Return(e, _) => expr(e, cat),
            Stmt::If(c, b, _) => {
                expr(c, cat);
                rename(b, cat);
            }
            Stmt::Loop(_, b, _) => rename(b, cat),
        }
    }
}

/// The examples rendered with `cat`'s abbreviations; examples that use a
/// skill the catalogue lacks are left out.
pub fn examples(cat: &Catalogue) -> Vec<(String, String, String, String)> {
    EXAMPLES
        .iter()
        .filter_map(|ex| {
            let mut p: Program = parse(ex.program).ok()?;
            super::interp::check(&p, cat).ok()?;
            rename(&mut p.body, cat);
            Some((
                ex.scene.to_string(),
                ex.task.to_string(),
                write_program(&p),
                ex.reason.to_string(),
            ))
        })
        .collect()
}

/// The planning prompt for `task` (instruction) with `scene` (the
/// briefing every method sees).
pub fn planning_prompt(cat: &Catalogue, scene: &str, task: &str) -> String {
    let mut s = String::new();
    s.push_str(
        "You are a drone pilot. You write a plan in MiniSpec, a small language for drone programs, \
         that carries out the user's task. If the task is unclear or cannot be done, give advice \
         with the log skill instead.\n\n",
    );
    s.push_str(
        "Inputs: the system skill description (the skills the drone has), the scene description \
         (what is known about the room and objects) and the task description. Prefer high-level \
         skills where they fit. Call skills by their abbreviations.\n\n",
    );
    s.push_str("MiniSpec syntax:\n");
    s.push_str(SYNTAX);
    s.push_str(
        "\nA skill call returns a value: a point 'x;y;z' for skills with a position output, \
         True otherwise, and False when the skill fails. A failing call that is not assigned or \
         tested ends the plan. Points are written as strings, e.g. '1.5;0;1.2' (metres, NWU frame: \
         x forward at the start, y left, z up).\n\n",
    );
    s.push_str("High-level skills:\n");
    for sk in cat.skills.iter().filter(|s| s.high_level) {
        s.push_str(&sk.catalogue_line());
        s.push('\n');
    }
    s.push_str("\nLow-level skills:\n");
    for sk in cat.skills.iter().filter(|s| !s.high_level) {
        s.push_str(&sk.catalogue_line());
        s.push('\n');
    }
    s.push_str(
        "\nScene description: a short text about the room (its bounds), the drone's start and the \
         objects, zones and points known before the flight. Object positions not given must be \
         found with the perception skills.\n\n",
    );
    s.push_str(
        "Task description: a sentence, prefixed by [A] for an action task or [Q] for a question \
         (answer a question with the log skill).\n\n",
    );
    s.push_str("Guides:\n");
    s.push_str(
        "1. Read the task carefully; if a word is misspelt or ambiguous, choose the most \
         reasonable reading for a drone.\n",
    );
    s.push_str(
        "2. Check the scene: take off before any motion, stay inside the room and out of no-fly \
         zones, and finish with land or a precision landing.\n",
    );
    s.push_str(
        "3. Only use what is relevant: if an object's position is unknown, search for it with the \
         perception skills (turn and look, or move and look) before flying to it.\n",
    );
    s.push_str(
        "4. Keep the values a skill returns in variables (_1, _2, …) and test them with ?…{…} \
         before using them; use loops n{…} for repeated steps.\n\n",
    );
    s.push_str("Examples:\n");
    for (scene, task, program, reason) in examples(cat) {
        s.push_str(&format!(
            "'scene description': {scene}\n'task description': {task}\n'response': {program}\n'reason': {reason}\n\n"
        ));
    }
    s.push_str("Error message (from a previous attempt, if any): none\n\n");
    s.push_str(
        "Now write the plan. Answer with the response only: one MiniSpec program on one line, \
         nothing else.\n",
    );
    s.push_str(&format!(
        "'scene description': {}\n'task description': [A] {}\n'response':",
        scene.trim().replace('\n', " "),
        task.trim()
    ));
    s
}
