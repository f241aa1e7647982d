//! The plan of a run: a [`SystemSpec`] checked against the FMUs' model descriptions and
//! resolved to value references, before any FMU is instantiated. Every error names the
//! item (instance, variable, connection) and suggests a close name where there is one.

use crate::csv::InputTable;
use crate::error::{Error, Result};
use crate::spec::{did_you_mean, Algorithm, StartValue, SystemSpec};
use fmi_import::md::{Causality, VarType, Variability};
use fmi_import::Fmu;

/// Runs take fewer communication steps than this.
pub const MAX_STEPS: u64 = 1_000_000_000;

/// A variable of one instance: the instance's index in the plan, its value reference and
/// type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarRef {
    /// The instance's index in [`Plan::names`].
    pub instance: usize,
    /// The variable's value reference in its FMU.
    pub vr: u32,
    /// The variable's type, which picks the getter and setter it is exchanged with.
    pub ty: VarType,
}

/// A connection resolved to value references.
#[derive(Debug, Clone)]
pub(crate) struct Link {
    pub(crate) from: VarRef,
    pub(crate) to: VarRef,
    /// The source variable's name, for messages.
    pub(crate) from_name: String,
    pub(crate) factor: f64,
    pub(crate) offset: f64,
}

/// A start value resolved to its variable.
#[derive(Debug, Clone)]
pub(crate) struct StartSet {
    pub(crate) var: VarRef,
    pub(crate) value: StartValue,
    /// Whether FMI 2.0 allows setting it in initialization mode too (an input, or a
    /// variable with initial = "exact"), where it is set again.
    pub(crate) settable_in_init: bool,
}

/// Everything a run needs, checked against the model descriptions before any step.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The instances' names, in the system's order.
    pub names: Vec<String>,
    /// Index into the FMUs passed to [`Plan::new`], per instance.
    pub fmu_of: Vec<usize>,
    pub(crate) starts: Vec<Vec<StartSet>>,
    pub(crate) links: Vec<Link>,
    /// The recorded variables and their column names.
    pub record: Vec<(VarRef, String)>,
    /// The order the instances step in, as indices into `names`: the system's `order` under Gauss–Seidel, else `0..n`.
    pub order: Vec<usize>,
    /// The run's start time \[s\].
    pub start: f64,
    /// The run's stop time \[s\].
    pub stop: f64,
    /// The communication step size \[s\].
    pub step: f64,
    /// How outputs reach inputs within a step: all before stepping (Jacobi) or instance by instance (Gauss–Seidel).
    pub algorithm: Algorithm,
    /// Input-file columns: the input, its column, and whether it is held piecewise
    /// constant (Integer, Boolean and discrete or tunable Real inputs) rather than
    /// interpolated.
    pub(crate) inputs: Vec<(VarRef, usize, bool)>,
    pub(crate) input_table: Option<InputTable>,
}

fn lookup(
    fmus: &[&Fmu],
    names: &[String],
    fmu_of: &[usize],
    inst: &str,
    var: &str,
    what: &str,
) -> Result<(VarRef, Causality)> {
    lookup_var(fmus, names, fmu_of, inst, var, what).map(|(r, v)| (r, v.causality()))
}

/// The variable `inst.var` and its reference, looked up once; the error names what was
/// looked for and suggests a near name.
fn lookup_var<'a>(
    fmus: &[&'a Fmu],
    names: &[String],
    fmu_of: &[usize],
    inst: &str,
    var: &str,
    what: &str,
) -> Result<(VarRef, &'a fmi_import::md::ScalarVariable)> {
    let i = names.iter().position(|n| n == inst).ok_or_else(|| {
        Error::System(format!(
            "{what}: unknown instance \"{inst}\"{}",
            did_you_mean(inst, names.iter().map(String::as_str))
        ))
    })?;
    let md = &fmus[fmu_of[i]].md;
    let v = md.variable(var).ok_or_else(|| {
        Error::System(format!(
            "{what}: instance \"{inst}\" ({}) has no variable \"{var}\"{}",
            md.model_name,
            did_you_mean(var, md.model_variables.variables.iter().map(|v| v.name.as_str()))
        ))
    })?;
    if let Some(why) = &v.unsupported {
        return Err(Error::System(format!(
            "{what}: \"{inst}.{var}\" is {why}, which rampsim cannot exchange"
        )));
    }
    Ok((VarRef { instance: i, vr: v.value_reference, ty: v.var_type() }, v))
}

impl Plan {
    /// Checks `spec` against the model descriptions of `fmus` (which its instances index):
    /// every name, causality, type and the experiment, before anything is instantiated.
    pub fn new(fmus: &[&Fmu], spec: &SystemSpec) -> Result<Self> {
        let e = &spec.experiment;
        let (start, stop, step, algorithm) = (e.start, e.stop, e.step, e.algorithm);
        let (order, record, connections) = (&e.order, &spec.record, &spec.connections);
        if !(step > 0.0) || !step.is_finite() {
            return Err(Error::System(format!("the step size must be positive, not {step}")));
        }
        if !(stop > start) || !stop.is_finite() || !start.is_finite() {
            return Err(Error::System(format!(
                "the stop time {stop} must come after the start time {start}"
            )));
        }
        // Near large times a step can fall below the spacing of f64 times: t + h = t.
        let t_max = start.abs().max(stop.abs());
        if t_max + step == t_max {
            return Err(Error::System(format!(
                "a step of {step} s is below the resolution of times near {t_max:e} s (adjacent f64 values differ by {:e} s there): \
                    choose a larger step or an earlier start",
                t_max * f64::EPSILON
            )));
        }
        let steps = ((stop - start) / step).ceil();
        if !(steps < MAX_STEPS as f64) {
            return Err(Error::System(format!(
                "from {start} to {stop} in steps of {step} is {steps:.3e} communication steps; a run takes fewer than {MAX_STEPS}: choose a \
                    longer step"
            )));
        }
        if spec.instances.is_empty() {
            return Err(Error::System("the system has no instances".into()));
        }
        let names: Vec<String> = spec.instances.iter().map(|d| d.name.clone()).collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(Error::System(format!("instance name \"{n}\" is used twice")));
            }
            if n.is_empty() {
                return Err(Error::System("an instance has an empty name".into()));
            }
            if n.contains('.') {
                // "instance.variable" splits at the first dot, so an instance name has none.
                return Err(Error::System(format!(
                    "instance name \"{n}\" contains a dot, which separates an instance from its variable in \"instance.variable\": name it \"{}\" \
                        (the model name, such as Modelica.Blocks.Math.Add, may keep its dots)",
                    n.replace('.', "_")
                )));
            }
        }
        for d in &spec.instances {
            if d.fmu >= fmus.len() {
                return Err(Error::System(format!(
                    "instance \"{}\" names FMU {} of {}",
                    d.name,
                    d.fmu,
                    fmus.len()
                )));
            }
        }
        let fmu_of: Vec<usize> = spec.instances.iter().map(|d| d.fmu).collect();
        let mut starts = Vec::new();
        for d in &spec.instances {
            let mut s = Vec::new();
            for (var, val) in &d.start {
                let (r, v) = lookup_var(fmus, &names, &fmu_of, &d.name, var, "start value")?;
                let c = v.causality();
                let md = &fmus[fmu_of[r.instance]].md;
                // An Enumeration's value may be given by its item's name (as SSP files do).
                let enum_value;
                let val = match val {
                    StartValue::Text(item) if v.enumeration.is_some() => {
                        let items = md.enumeration_item_values(v);
                        // By its item's name, or by its value as a command line gives it.
                        let by_value = item.trim().parse::<i64>().ok().map(|x| (String::new(), x));
                        let Some((_, value)) =
                            items.iter().find(|(n, _)| n == item).or(by_value.as_ref())
                        else {
                            let known: Vec<String> =
                                items.iter().map(|(n, v)| format!("{n} = {v}")).collect();
                            return Err(Error::System(format!(
                                "start value: Enumeration \"{}.{var}\" has no item \"{item}\" (its items: {})",
                                d.name,
                                if known.is_empty() { "none declared".to_string() } else { known.join(", ") }
                            )));
                        };
                        enum_value = StartValue::Int((*value).into());
                        &enum_value
                    }
                    // A whole number written as a float ("jointCase" = 1.0) is that Integer,
                    // within ±2^53, where a float holds every integer (a larger one may be
                    // the float's rounding of the integer meant).
                    StartValue::Real(x)
                        if r.ty == VarType::Integer
                            && x.fract() == 0.0
                            && x.abs() <= crate::execution::EXACT_INTEGER as f64 =>
                    {
                        enum_value = StartValue::Int(*x as i128);
                        &enum_value
                    }
                    // Text from a command line: an Integer's digits, a Boolean's word, typed
                    // here, where the variable is looked up (the one place).
                    StartValue::Text(text) if r.ty == VarType::Integer => {
                        let t = text.trim();
                        // i128 holds every FMI integer type, UInt64's maximum included; the
                        // type's own range is checked below.
                        let i = t.parse::<i128>().map_err(|_| {
                            Error::System(format!(
                                "start value: \"{}.{var}\": \"{t}\" is not an integer",
                                d.name
                            ))
                        })?;
                        enum_value = StartValue::Int(i);
                        &enum_value
                    }
                    StartValue::Text(text) if r.ty == VarType::Boolean => {
                        enum_value = StartValue::Bool(match text.trim() {
                            "true" | "1" => true,
                            "false" | "0" => false,
                            t => {
                                return Err(Error::System(format!(
                                    "start value: \"{}.{var}\": \"{t}\" is not true or false",
                                    d.name
                                )))
                            }
                        });
                        &enum_value
                    }
                    // A Real given with a unit ("45deg"): in the variable's own unit.
                    StartValue::Text(text) if r.ty == VarType::Real => {
                        let x = crate::units::real_value(md, v, text).map_err(|e| {
                            Error::System(format!("start value: \"{}.{var}\": {e}", d.name))
                        })?;
                        enum_value = StartValue::Real(x);
                        &enum_value
                    }
                    _ => val,
                };
                if !matches!(c, Causality::Parameter | Causality::Input) {
                    return Err(Error::System(format!(
                        "start value: \"{}.{var}\" is {c:?}, only parameters and inputs can be set",
                        d.name
                    )));
                }
                let ok = matches!(
                    (r.ty, val),
                    (VarType::Real, StartValue::Real(_) | StartValue::Int(_))
                        | (VarType::Integer, StartValue::Int(_))
                        | (VarType::Boolean, StartValue::Bool(_) | StartValue::Int(0 | 1))
                        | (VarType::String, StartValue::Text(_))
                );
                if !ok {
                    return Err(Error::System(format!(
                        "start value: \"{}.{var}\" is {} but was given {}",
                        d.name,
                        r.ty.name(),
                        val.describe()
                    )));
                }
                if let (VarType::Integer, StartValue::Int(i)) = (r.ty, val) {
                    let (lo, hi, what) = fmus[fmu_of[r.instance]].integer_range(r.vr);
                    if *i < lo || *i > hi {
                        return Err(Error::System(format!("start value: \"{}.{var}\" = {i} is outside the range of {what} ({lo} to {hi})", d.name)));
                    }
                }
                // The FMU's own bounds, checked before anything is instantiated (the FMU
                // checks them again; this names the file's value, not a setter's).
                // An integer's against its integer bounds, exactly (as f64 they would round
                // beyond 2^53).
                if let (VarType::Integer, StartValue::Int(i)) = (r.ty, val) {
                    let attrs = v.integer.as_ref().or(v.enumeration.as_ref());
                    let (min, max) = (attrs.and_then(|a| a.min), attrs.and_then(|a| a.max));
                    if min.is_some_and(|m| *i < i128::from(m))
                        || max.is_some_and(|m| *i > i128::from(m))
                    {
                        let bound =
                            |b: Option<i64>| b.map_or("none".to_string(), |b| b.to_string());
                        return Err(Error::System(format!(
                            "start value: \"{}.{var}\" = {i} is outside its declared range (min {}, max {} in {}'s model description)",
                            d.name,
                            bound(min),
                            bound(max),
                            md.model_name
                        )));
                    }
                }
                let x = match val {
                    StartValue::Real(x) => Some(*x),
                    StartValue::Int(i) if r.ty == VarType::Real => Some(*i as f64),
                    _ => None,
                };
                if let Some(x) = x {
                    if !x.is_finite() {
                        return Err(Error::System(format!(
                            "start value: \"{}.{var}\" = {x} is not finite",
                            d.name
                        )));
                    }
                    // A Float32 takes the nearest f32: not infinity or zero for a finite
                    // value that is not zero.
                    if fmus[fmu_of[r.instance]].is_float32(r.vr) {
                        if let Some(why) = fmi_import::md3::float32_misfit(x) {
                            return Err(Error::System(format!(
                                "start value: \"{}.{var}\" = {x:e} is {why}",
                                d.name
                            )));
                        }
                    }
                    let (min, max) = v.range();
                    if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                        let bound =
                            |b: Option<f64>| b.map_or("none".to_string(), |b| b.to_string());
                        return Err(Error::System(format!(
                            "start value: \"{}.{var}\" = {} is outside its declared range (min {}, max {} in {}'s model description)",
                            d.name,
                            match val {
                                StartValue::Int(i) => i.to_string(),
                                _ => x.to_string(),
                            },
                            bound(min),
                            bound(max),
                            md.model_name
                        )));
                    }
                }
                let settable_in_init = v.settable_in_initialization();
                s.push(StartSet { var: r, value: val.clone(), settable_in_init });
            }
            starts.push(s);
        }
        let mut links = Vec::new();
        for c in connections {
            let label = format!("connection {}.{} -> {}.{}", c.from.0, c.from.1, c.to.0, c.to.1);
            let (f, fc) = lookup(fmus, &names, &fmu_of, &c.from.0, &c.from.1, &label)?;
            let (t, tc) = lookup(fmus, &names, &fmu_of, &c.to.0, &c.to.1, &label)?;
            if fc != Causality::Output {
                return Err(Error::System(format!(
                    "{label}: \"{}.{}\" is {fc:?}, a connection starts at an output",
                    c.from.0, c.from.1
                )));
            }
            if tc != Causality::Input {
                return Err(Error::System(format!(
                    "{label}: \"{}.{}\" is {tc:?}, a connection ends at an input",
                    c.to.0, c.to.1
                )));
            }
            if f.ty != t.ty {
                return Err(Error::System(format!(
                    "{label}: connects {} to {}",
                    f.ty.name(),
                    t.ty.name()
                )));
            }
            if f.ty == VarType::String {
                return Err(Error::System(format!(
                    "{label}: String variables cannot be connected"
                )));
            }
            if links.iter().any(|l: &Link| l.to == t) {
                return Err(Error::System(format!(
                    "{label}: input \"{}.{}\" is connected twice",
                    c.to.0, c.to.1
                )));
            }
            links.push(Link {
                from: f,
                to: t,
                from_name: c.from.1.clone(),
                factor: c.factor,
                offset: c.offset,
            });
        }
        let mut rec = Vec::new();
        if record.is_empty() {
            for (i, n) in names.iter().enumerate() {
                for v in fmus[fmu_of[i]].md.outputs() {
                    let h =
                        if names.len() == 1 { v.name.clone() } else { format!("{n}.{}", v.name) };
                    rec.push((VarRef { instance: i, vr: v.value_reference, ty: v.var_type() }, h));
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
                rec.push((v, r.clone()));
            }
        }
        if algorithm == Algorithm::Jacobi && !order.is_empty() {
            return Err(Error::System("order: only Gauss-Seidel steps instances in an order; with algorithm = \"jacobi\" leave it out".into()));
        }
        let order: Vec<usize> = if algorithm == Algorithm::GaussSeidel && !order.is_empty() {
            let mut o = Vec::new();
            for n in order {
                let i = names.iter().position(|x| x == n).ok_or_else(|| {
                    Error::System(format!(
                        "order: unknown instance \"{n}\"{}",
                        did_you_mean(n, names.iter().map(String::as_str))
                    ))
                })?;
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
        let mut input_table = spec.input_table.clone();
        // A column named "cmd.heading [deg]" holds values in that unit (the variable's own or
        // a display unit): converted here, where the variable is looked up.
        if let Some(tab) = &mut input_table {
            for col in 0..tab.names.len() {
                let Some((base, unit)) =
                    tab.names[col].strip_suffix(']').and_then(|n| n.rsplit_once(" ["))
                else {
                    continue;
                };
                let (base, unit) = (base.trim().to_string(), unit.trim().to_string());
                let md = &fmus[fmu_of[0]].md;
                let var = md.variable(&base).ok_or_else(|| {
                    Error::System(format!(
                        "input file: column \"{}\": no variable \"{base}\"",
                        tab.names[col]
                    ))
                })?;
                if var.var_type() != VarType::Real {
                    return Err(Error::System(format!(
                        "input file: column \"{}\": a unit is for Real inputs, and \"{base}\" is not one",
                        tab.names[col]
                    )));
                }
                let (f, o) = crate::units::unit_map(md, var, &unit).map_err(|e| {
                    Error::System(format!("input file: column \"{}\": {e}", tab.names[col]))
                })?;
                if (f, o) != (1.0, 0.0) {
                    tab.columns[col].iter_mut().for_each(|x| *x = (*x - o) / f);
                }
                tab.names[col] = base;
            }
        }
        if let Some(tab) = &input_table {
            for (col, n) in tab.names.iter().enumerate() {
                let (v, c) = lookup(fmus, &names, &fmu_of, &names[0], n, "input file")?;
                if c != Causality::Input {
                    return Err(Error::System(format!(
                        "input file: column \"{n}\" is {c:?}, not an input"
                    )));
                }
                let variability = fmus[fmu_of[0]].md.variable(n).map(|x| x.variability());
                let held = v.ty != VarType::Real
                    || matches!(variability, Some(Variability::Discrete | Variability::Tunable));
                let bad = |what: &str| {
                    Error::System(format!(
                        "input file: column \"{n}\" feeds {} input \"{n}\", {what}",
                        v.ty.name()
                    ))
                };
                match v.ty {
                    VarType::String => {
                        return Err(bad("which an input file cannot set (it holds numbers)"))
                    }
                    VarType::Integer => {
                        if let Some(x) = tab.columns[col].iter().find(|x| {
                            x.fract() != 0.0 || !(**x >= i32::MIN as f64 && **x <= i32::MAX as f64)
                        }) {
                            return Err(bad(&format!("but holds {x}, not a 32-bit integer")));
                        }
                    }
                    VarType::Boolean => {
                        if let Some(x) = tab.columns[col].iter().find(|x| **x != 0.0 && **x != 1.0)
                        {
                            return Err(bad(&format!("but holds {x}, not 0, 1, true or false")));
                        }
                    }
                    VarType::Real => {}
                }
                if links.iter().any(|l| l.to == v) {
                    return Err(Error::System(format!(
                        "input file: input \"{n}\" is also connected"
                    )));
                }
                // Every value of the file within the FMU's declared range, named by its row
                // (not as an interpolated value at some time of the run).
                if let Some(var) = fmus[fmu_of[0]].md.variable(n) {
                    let (min, max) = var.range();
                    let out = tab.columns[col].iter().enumerate().find(|(_, x)| {
                        min.is_some_and(|m| **x < m) || max.is_some_and(|m| **x > m)
                    });
                    if let Some((k, x)) = out {
                        let bound =
                            |b: Option<f64>| b.map_or("none".to_string(), |b| b.to_string());
                        return Err(Error::System(format!(
                            "input file: row {} (time {}): column \"{n}\" = {x} is outside its declared range (min {}, max {} in {}'s model description)",
                            k + 1,
                            tab.time[k],
                            bound(min),
                            bound(max),
                            fmus[fmu_of[0]].md.model_name
                        )));
                    }
                }
                inputs.push((v, col, held));
            }
        }
        Ok(Plan {
            names,
            fmu_of,
            starts,
            links,
            record: rec,
            order,
            start,
            stop,
            step,
            algorithm,
            inputs,
            input_table,
        })
    }
}
