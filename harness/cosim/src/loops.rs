//! Algebraic loops: a cycle of connections through outputs that depend directly on the
//! inputs before them (an output's `dependencies` in the FMU's ModelStructure). A
//! fixed-step master does not solve such a loop; it breaks it by a step delay. The plan
//! names each loop and says where it is broken.

use crate::spec::Algorithm;
use fmi_import::md::{Causality, ModelDescription};
use std::collections::{BTreeMap, BTreeSet};

/// The most loops named (a system of many FMUs could have very many).
const MAX_NAMED: usize = 5;

/// A connected variable: (instance, type, value reference); FMI 2.0 numbers each type's
/// value references apart.
pub(crate) type Node = (usize, &'static str, u32);

/// A variable of one instance: (type, value reference).
type Var = (&'static str, u32);

/// Each output's inputs by value reference, where the description declares them: an
/// output without a `dependencies` attribute is left out (FMI 2.0 reads it as depending
/// on every input, which would make every feedback a loop).
fn feedthrough(md: &ModelDescription) -> BTreeMap<Var, Vec<Var>> {
    let vars = &md.model_variables.variables;
    let mut out = BTreeMap::new();
    for u in md.model_structure.outputs.iter().flat_map(|o| &o.unknowns) {
        let (Some(deps), Some(o)) = (&u.dependencies, vars.get(u.index.wrapping_sub(1))) else {
            continue;
        };
        let inputs = deps
            .iter()
            .filter_map(|&d| vars.get(d.wrapping_sub(1)))
            .filter(|v| v.causality() == Causality::Input)
            .map(|v| (v.var_type().name(), v.value_reference))
            .collect();
        out.insert((o.var_type().name(), o.value_reference), inputs);
    }
    out
}

/// Warnings naming each algebraic loop of the connections `links` (output, input; at most
/// [`MAX_NAMED`]) and where the data exchange breaks it. `mds` and `names` are by
/// instance; `order` is the stepping order.
pub(crate) fn algebraic_loops(
    mds: &[&ModelDescription],
    names: &[String],
    links: &[(Node, Node)],
    algorithm: Algorithm,
    order: &[usize],
) -> Vec<String> {
    let through: Vec<BTreeMap<Var, Vec<Var>>> = mds.iter().map(|md| feedthrough(md)).collect();
    let mut next: BTreeMap<Node, Vec<(Node, Option<usize>)>> = BTreeMap::new();
    for (k, &(from, to)) in links.iter().enumerate() {
        next.entry(from).or_default().push((to, Some(k)));
        // Through the receiving instance: its input to every output that depends on it.
        for (out, ins) in &through[to.0] {
            if ins.contains(&(to.1, to.2)) {
                next.entry(to).or_default().push(((to.0, out.0, out.1), None));
            }
        }
    }
    let name = |(i, ty, vr): Node| {
        let v = mds[i]
            .model_variables
            .variables
            .iter()
            .find(|v| v.value_reference == vr && v.var_type().name() == ty);
        format!("{}.{}", names[i], v.map_or("?", |v| v.name.as_str()))
    };
    let mut found: Vec<Vec<(Node, Option<usize>)>> = Vec::new();
    let mut seen: BTreeSet<BTreeSet<Node>> = BTreeSet::new();
    let mut done: BTreeSet<Node> = BTreeSet::new();
    for &start in next.keys() {
        if done.contains(&start) || found.len() >= MAX_NAMED {
            continue;
        }
        // Depth first with an explicit path: an edge back into the path closes a loop.
        let mut path: Vec<(Node, Option<usize>)> = vec![(start, None)];
        let mut at: Vec<usize> = vec![0];
        while let Some(&(node, _)) = path.last() {
            let edges = next.get(&node).map_or(&[][..], Vec::as_slice);
            let i = *at.last().unwrap_or(&0);
            if i >= edges.len() || found.len() >= MAX_NAMED {
                done.insert(node);
                path.pop();
                at.pop();
                continue;
            }
            *at.last_mut().expect("a frame per node") += 1;
            let (to, link) = edges[i];
            if let Some(p) = path.iter().position(|(n, _)| *n == to) {
                let mut cycle: Vec<(Node, Option<usize>)> = path[p..].to_vec();
                // The edge into the first node is the one that closes the loop.
                cycle[0].1 = link;
                let set: BTreeSet<Node> = cycle.iter().map(|c| c.0).collect();
                if seen.insert(set) {
                    found.push(cycle);
                }
            } else if !done.contains(&to) {
                path.push((to, link));
                at.push(0);
            }
        }
    }
    found
        .iter()
        .map(|cycle| {
            let mut text: Vec<String> = cycle.iter().map(|c| name(c.0)).collect();
            text.push(name(cycle[0].0));
            // The links of the loop, each (link, its position).
            let loop_links: Vec<usize> = cycle.iter().filter_map(|c| c.1).collect();
            let broken = match algorithm {
                Algorithm::Jacobi => "Jacobi breaks it by the step delay: every input takes its source's output of the previous communication point".to_string(),
                Algorithm::GaussSeidel => {
                    let pos = |i: usize| order.iter().position(|&o| o == i).unwrap_or(usize::MAX);
                    // A link from an instance that steps later than (or as) its target
                    // carries the output of the previous step.
                    let late = loop_links.iter().map(|&k| links[k]).find(|(f, t)| pos(f.0) >= pos(t.0));
                    match late {
                        Some((f, t)) => format!(
                            "Gauss-Seidel breaks it at {} -> {}: \"{}\" steps first and takes that output of the previous step",
                            name(f),
                            name(t),
                            names[t.0]
                        ),
                        None => "Gauss-Seidel breaks it by the step delay".to_string(),
                    }
                }
            };
            format!(
                "algebraic loop: {} (each output depends directly on the input before it, as its FMU's ModelStructure declares); {broken}",
                text.join(" -> ")
            )
        })
        .collect()
}
