//! The master algorithm: fixed-step co-simulation of a system of FMU instances, with
//! Jacobi or Gauss–Seidel data exchange.

use crate::csv::{CsvWriter, InputTable};
use crate::error::{Error, Result};
use crate::fmi::{Instance, StepResult};
use crate::fmu::Fmu;
use crate::md::{Causality, VarType};
use crate::system::{did_you_mean, Algorithm, Connection, StartValue};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A variable of one instance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarRef {
    pub instance: usize,
    pub vr: u32,
    pub ty: VarType,
}

#[derive(Debug, Clone)]
struct Link {
    from: VarRef,
    to: VarRef,
    factor: f64,
    offset: f64,
}

/// Everything a run needs, checked against the model descriptions before any step.
#[derive(Debug, Clone)]
pub struct Plan {
    pub names: Vec<String>,
    /// Index into the FMUs passed to [`Plan::new`], per instance.
    pub fmu_of: Vec<usize>,
    starts: Vec<Vec<(VarRef, String, StartValue)>>,
    links: Vec<Link>,
    pub record: Vec<(VarRef, String)>,
    pub order: Vec<usize>,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub algorithm: Algorithm,
    inputs: Vec<(VarRef, usize)>,
    input_table: Option<InputTable>,
}

/// What one instance of the plan is.
pub struct InstanceDecl<'a> {
    pub name: &'a str,
    pub fmu: usize,
    pub start: Vec<(String, StartValue)>,
}

fn lookup(fmus: &[&Fmu], names: &[String], fmu_of: &[usize], inst: &str, var: &str, what: &str) -> Result<(VarRef, Causality)> {
    let i = names
        .iter()
        .position(|n| n == inst)
        .ok_or_else(|| Error::System(format!("{what}: unknown instance \"{inst}\"{}", did_you_mean(inst, names.iter().map(String::as_str)))))?;
    let md = &fmus[fmu_of[i]].md;
    let v = md.variable(var).ok_or_else(|| {
        Error::System(format!(
            "{what}: instance \"{inst}\" ({}) has no variable \"{var}\"{}",
            md.model_name,
            did_you_mean(var, md.model_variables.variables.iter().map(|v| v.name.as_str()))
        ))
    })?;
    Ok((VarRef { instance: i, vr: v.value_reference, ty: v.var_type() }, v.causality()))
}

impl Plan {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        fmus: &[&Fmu],
        decls: &[InstanceDecl],
        connections: &[Connection],
        record: &[String],
        (start, stop, step): (f64, f64, f64),
        algorithm: Algorithm,
        order: &[String],
        input_table: Option<InputTable>,
    ) -> Result<Self> {
        if !(step > 0.0) || !step.is_finite() {
            return Err(Error::System(format!("the step size must be positive, not {step}")));
        }
        if !(stop > start) || !stop.is_finite() || !start.is_finite() {
            return Err(Error::System(format!("the stop time {stop} must come after the start time {start}")));
        }
        let names: Vec<String> = decls.iter().map(|d| d.name.to_string()).collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(Error::System(format!("instance name \"{n}\" is used twice")));
            }
            if n.is_empty() || n.contains('.') {
                return Err(Error::System(format!("instance name \"{n}\" must be non-empty and contain no dot")));
            }
        }
        let fmu_of: Vec<usize> = decls.iter().map(|d| d.fmu).collect();
        let mut starts = Vec::new();
        for d in decls {
            let mut s = Vec::new();
            for (var, val) in &d.start {
                let (r, c) = lookup(fmus, &names, &fmu_of, d.name, var, "start value")?;
                if !matches!(c, Causality::Parameter | Causality::Input) {
                    return Err(Error::System(format!("start value: \"{}.{var}\" is {c:?}, only parameters and inputs can be set", d.name)));
                }
                let ok = matches!(
                    (r.ty, val),
                    (VarType::Real, StartValue::Real(_) | StartValue::Int(_))
                        | (VarType::Integer, StartValue::Int(_))
                        | (VarType::Boolean, StartValue::Bool(_) | StartValue::Int(_))
                        | (VarType::String, StartValue::Text(_))
                );
                if !ok {
                    return Err(Error::System(format!("start value: \"{}.{var}\" is {} but was given {val:?}", d.name, r.ty.name())));
                }
                s.push((r, var.clone(), val.clone()));
            }
            starts.push(s);
        }
        let mut links = Vec::new();
        for c in connections {
            let label = format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1);
            let (f, fc) = lookup(fmus, &names, &fmu_of, &c.from.0, &c.from.1, &label)?;
            let (t, tc) = lookup(fmus, &names, &fmu_of, &c.to.0, &c.to.1, &label)?;
            if fc != Causality::Output {
                return Err(Error::System(format!("{label}: \"{}.{}\" is {fc:?}, a connection starts at an output", c.from.0, c.from.1)));
            }
            if tc != Causality::Input {
                return Err(Error::System(format!("{label}: \"{}.{}\" is {tc:?}, a connection ends at an input", c.to.0, c.to.1)));
            }
            if f.ty != t.ty {
                return Err(Error::System(format!("{label}: connects {} to {}", f.ty.name(), t.ty.name())));
            }
            if f.ty == VarType::String {
                return Err(Error::System(format!("{label}: String variables cannot be connected")));
            }
            if links.iter().any(|l: &Link| l.to == t) {
                return Err(Error::System(format!("{label}: input \"{}.{}\" is connected twice", c.to.0, c.to.1)));
            }
            links.push(Link { from: f, to: t, factor: c.factor, offset: c.offset });
        }
        let mut rec = Vec::new();
        if record.is_empty() {
            for (i, n) in names.iter().enumerate() {
                for v in fmus[fmu_of[i]].md.outputs() {
                    if v.var_type() != VarType::String {
                        let h = if names.len() == 1 { v.name.clone() } else { format!("{n}.{}", v.name) };
                        rec.push((VarRef { instance: i, vr: v.value_reference, ty: v.var_type() }, h));
                    }
                }
            }
        } else {
            for r in record {
                // "instance.variable"; with a single instance a plain variable name, which
                // may itself contain dots ("ramp.pitch"), is accepted too.
                let split = crate::system::split_name(r).ok().filter(|(i, _)| names.contains(i));
                let (inst, var) = match split {
                    Some(x) => x,
                    None if names.len() == 1 => (names[0].clone(), r.clone()),
                    None => crate::system::split_name(r)?,
                };
                let (v, _) = lookup(fmus, &names, &fmu_of, &inst, &var, "record")?;
                if v.ty == VarType::String {
                    return Err(Error::System(format!("record: \"{r}\" is a String")));
                }
                rec.push((v, r.clone()));
            }
        }
        let order: Vec<usize> = if algorithm == Algorithm::GaussSeidel && !order.is_empty() {
            let mut o = Vec::new();
            for n in order {
                let i = names
                    .iter()
                    .position(|x| x == n)
                    .ok_or_else(|| Error::System(format!("order: unknown instance \"{n}\"{}", did_you_mean(n, names.iter().map(String::as_str)))))?;
                if o.contains(&i) {
                    return Err(Error::System(format!("order: instance \"{n}\" appears twice")));
                }
                o.push(i);
            }
            if o.len() != names.len() {
                return Err(Error::System("order: every instance must appear exactly once".into()));
            }
            o
        } else {
            (0..names.len()).collect()
        };
        let mut inputs = Vec::new();
        if let Some(tab) = &input_table {
            for (col, n) in tab.names.iter().enumerate() {
                let (v, c) = lookup(fmus, &names, &fmu_of, &names[0], n, "input file")?;
                if c != Causality::Input || v.ty != VarType::Real {
                    return Err(Error::System(format!("input file: column \"{n}\" is not a Real input")));
                }
                if links.iter().any(|l| l.to == v) {
                    return Err(Error::System(format!("input file: input \"{n}\" is also connected")));
                }
                inputs.push((v, col));
            }
        }
        Ok(Plan { names, fmu_of, starts, links, record: rec, order, start, stop, step, algorithm, inputs, input_table })
    }
}

/// How a run went.
#[derive(Debug, Clone)]
pub struct Summary {
    pub steps: u64,
    pub final_time: f64,
    /// Set when an FMU ended the run itself (fmi2Discard).
    pub ended_early: Option<String>,
    pub wall: Duration,
}

/// Recorded Real variables of one instance, read with one fmi2GetReal: (instance, value
/// references, positions in the row, buffer).
type SampleGroup = (usize, Vec<u32>, Vec<usize>, Vec<f64>);

/// Every instance's state with the clock and step count, from [`Simulation::save`].
pub type SavedState = (f64, u64, Vec<Vec<u8>>);

/// A system being simulated: its instances and the values exchanged between them.
pub struct Simulation<'f> {
    pub plan: &'f Plan,
    pub instances: Vec<Instance<'f>>,
    /// Recorded Real variables grouped per instance (one fmi2GetReal each):
    /// (instance, value references, positions in the row, buffer).
    sample_groups: Vec<SampleGroup>,
    /// Latest value of every connection source, per link.
    link_values: Vec<f64>,
    pub time: f64,
    pub steps: u64,
}

fn read_one(inst: &mut Instance, v: VarRef) -> Result<f64> {
    Ok(match v.ty {
        VarType::Real => {
            let mut x = [0.0];
            inst.get_real(&[v.vr], &mut x)?;
            x[0]
        }
        VarType::Integer => {
            let mut x = [0];
            inst.get_integer(&[v.vr], &mut x)?;
            x[0] as f64
        }
        VarType::Boolean => {
            let mut x = [false];
            inst.get_boolean(&[v.vr], &mut x)?;
            x[0] as u8 as f64
        }
        VarType::String => f64::NAN,
    })
}

fn write_one(inst: &mut Instance, v: VarRef, x: f64) -> Result<()> {
    match v.ty {
        VarType::Real => inst.set_real(&[v.vr], &[x]),
        VarType::Integer => inst.set_integer(&[v.vr], &[x.round() as i32]),
        VarType::Boolean => inst.set_boolean(&[v.vr], &[x != 0.0]),
        VarType::String => Ok(()),
    }
}

impl<'f> Simulation<'f> {
    /// Instantiates every FMU, applies start values, and initializes the system.
    pub fn new(fmus: &[&'f Fmu], plan: &'f Plan, echo_info: bool) -> Result<Self> {
        let mut instances = Vec::with_capacity(plan.names.len());
        for (i, n) in plan.names.iter().enumerate() {
            instances.push(fmus[plan.fmu_of[i]].instantiate(n, echo_info)?);
        }
        let mut sample_groups: Vec<SampleGroup> = Vec::new();
        for (pos, (v, _)) in plan.record.iter().enumerate() {
            if v.ty != VarType::Real {
                continue;
            }
            match sample_groups.iter_mut().find(|g| g.0 == v.instance) {
                Some(g) => {
                    g.1.push(v.vr);
                    g.2.push(pos);
                    g.3.push(0.0);
                }
                None => sample_groups.push((v.instance, vec![v.vr], vec![pos], vec![0.0])),
            }
        }
        let mut sim = Simulation { plan, instances, sample_groups, link_values: vec![0.0; plan.links.len()], time: plan.start, steps: 0 };
        for (i, starts) in plan.starts.iter().enumerate() {
            let inst = &mut sim.instances[i];
            for (v, _, val) in starts {
                match val {
                    StartValue::Real(x) => write_one(inst, *v, *x)?,
                    StartValue::Int(x) => write_one(inst, *v, *x as f64)?,
                    StartValue::Bool(b) => write_one(inst, *v, *b as u8 as f64)?,
                    StartValue::Text(s) => inst.set_string(&[v.vr], &[s.as_str()])?,
                }
            }
        }
        for inst in &mut sim.instances {
            inst.setup_experiment(None, plan.start, Some(plan.stop))?;
            inst.enter_initialization_mode()?;
        }
        sim.apply_inputs(plan.start)?;
        for &i in &plan.order {
            sim.exchange_into(i)?;
        }
        for inst in &mut sim.instances {
            inst.exit_initialization_mode()?;
        }
        Ok(sim)
    }

    fn apply_inputs(&mut self, t: f64) -> Result<()> {
        if let Some(tab) = &self.plan.input_table {
            for &(v, col) in &self.plan.inputs {
                let x = tab.value(col, t);
                self.instances[v.instance].set_real(&[v.vr], &[x])?;
            }
        }
        Ok(())
    }

    /// Reads the sources of the links that feed instance `target` and sets its inputs.
    fn exchange_into(&mut self, target: usize) -> Result<()> {
        for (k, l) in self.plan.links.iter().enumerate() {
            if l.to.instance == target {
                let x = read_one(&mut self.instances[l.from.instance], l.from)?;
                self.link_values[k] = l.factor * x + l.offset;
                write_one(&mut self.instances[target], l.to, self.link_values[k])?;
            }
        }
        Ok(())
    }

    /// One communication step of size h. Returns Some(reason) when an FMU ends the run.
    pub fn step(&mut self, h: f64) -> Result<Option<String>> {
        let t = self.time;
        self.apply_inputs(t)?;
        let mut ended = None;
        match self.plan.algorithm {
            Algorithm::Jacobi => {
                // Every input from the outputs at t, then every step.
                for (k, l) in self.plan.links.iter().enumerate() {
                    let x = read_one(&mut self.instances[l.from.instance], l.from)?;
                    self.link_values[k] = l.factor * x + l.offset;
                }
                for (k, l) in self.plan.links.iter().enumerate() {
                    write_one(&mut self.instances[l.to.instance], l.to, self.link_values[k])?;
                }
                for inst in &mut self.instances {
                    if let StepResult::Discarded { terminated, last_successful_time } = inst.do_step(t, h)? {
                        ended.get_or_insert(format!(
                            "instance \"{}\" ended the run at t = {last_successful_time} (terminated: {terminated})",
                            inst.name
                        ));
                    }
                }
            }
            Algorithm::GaussSeidel => {
                for &i in &self.plan.order {
                    self.exchange_into(i)?;
                    let inst = &mut self.instances[i];
                    if let StepResult::Discarded { terminated, last_successful_time } = inst.do_step(t, h)? {
                        ended.get_or_insert(format!(
                            "instance \"{}\" ended the run at t = {last_successful_time} (terminated: {terminated})",
                            inst.name
                        ));
                        break;
                    }
                }
            }
        }
        self.steps += 1;
        self.time = t + h;
        Ok(ended)
    }

    /// The recorded variables' current values.
    pub fn sample(&mut self, out: &mut Vec<f64>) -> Result<()> {
        out.clear();
        out.resize(self.plan.record.len(), 0.0);
        for (pos, (v, _)) in self.plan.record.iter().enumerate() {
            if v.ty != VarType::Real {
                out[pos] = read_one(&mut self.instances[v.instance], *v)?;
            }
        }
        for (inst, vrs, positions, buf) in &mut self.sample_groups {
            self.instances[*inst].get_real(vrs, buf)?;
            for (p, x) in positions.iter().zip(buf.iter()) {
                out[*p] = *x;
            }
        }
        Ok(())
    }

    /// Saves every instance's state (for sweeps and what-if runs).
    pub fn save(&mut self) -> Result<SavedState> {
        let mut v = Vec::new();
        for inst in &mut self.instances {
            v.push(inst.save_state()?);
        }
        Ok((self.time, self.steps, v))
    }

    pub fn restore(&mut self, saved: &SavedState) -> Result<()> {
        for (inst, s) in self.instances.iter_mut().zip(&saved.2) {
            inst.restore_state(s, saved.0)?;
        }
        self.time = saved.0;
        self.steps = saved.1;
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<()> {
        for inst in &mut self.instances {
            inst.terminate()?;
        }
        Ok(())
    }
}

fn isclose(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Options of a run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Show a progress bar on stderr when the run takes over a second (and stderr is a
    /// terminal).
    pub progress: bool,
    /// Echo the FMUs' informational log messages.
    pub echo_info: bool,
}

/// Runs the plan from start to stop, writing a CSV row per communication point. On an
/// error the rows written so far stay in the file, flushed.
pub fn run(fmus: &[&Fmu], plan: &Plan, out: &mut CsvWriter, opts: &RunOptions) -> Result<Summary> {
    let t0 = Instant::now();
    let r = run_inner(fmus, plan, out, opts, t0);
    let f = out.flush();
    let s = r?;
    f?;
    Ok(s)
}

fn run_inner(fmus: &[&Fmu], plan: &Plan, out: &mut CsvWriter, opts: &RunOptions, t0: Instant) -> Result<Summary> {
    let mut sim = Simulation::new(fmus, plan, opts.echo_info)?;
    let mut row = Vec::with_capacity(plan.record.len());
    sim.sample(&mut row)?;
    out.row(sim.time, &row)?;
    let total = ((plan.stop - plan.start) / plan.step).ceil() as u64;
    let mut bar: Option<indicatif::ProgressBar> = None;
    let mut ended = None;
    loop {
        let t = sim.time;
        if t > plan.stop || isclose(t, plan.stop) {
            break;
        }
        let mut next = plan.start + (sim.steps + 1) as f64 * plan.step;
        if next > plan.stop && !isclose(next, plan.stop) {
            next = plan.stop;
        }
        let h = next - t;
        match sim.step(h) {
            Ok(None) => {}
            Ok(Some(why)) => {
                ended = Some(why);
            }
            Err(e) => {
                if let Some(b) = &bar {
                    b.abandon();
                }
                return Err(e);
            }
        }
        sim.time = next;
        sim.sample(&mut row)?;
        out.row(sim.time, &row)?;
        if ended.is_some() {
            break;
        }
        if opts.progress && sim.steps % 256 == 0 {
            if bar.is_none() && t0.elapsed() > Duration::from_secs(1) && std::io::stderr().is_terminal() {
                let b = indicatif::ProgressBar::new(total);
                b.set_style(
                    indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps, t = {msg} s, eta {eta}")
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                bar = Some(b);
            }
            if let Some(b) = &bar {
                b.set_position(sim.steps);
                b.set_message(format!("{:.1}", sim.time));
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if ended.is_none() {
        sim.terminate()?;
    }
    Ok(Summary { steps: sim.steps, final_time: sim.time, ended_early: ended, wall: t0.elapsed() })
}
