//! The ShipRampShip FMU's variables (docs/interfaces.md), each declared once in value-reference
//! order.

use super::*;

/// Per vessel outputs.
pub struct VesselOut {
    pub heave: RealVar,
    pub z: RealVar,
    pub attitude: [RealVar; 3],
    pub heave_rate: RealVar,
    pub roll_rate: RealVar,
    pub pitch_rate: RealVar,
}

/// A vessel's viscous damping beyond the hull's own (see `HullParams`).
pub struct ViscousVars {
    pub zeta_heave: RealVar,
    pub zeta_pitch: RealVar,
    pub quadratic: [RealVar; 6],
}

fn viscous_vars(b: &mut ModelBuilder, v: &str) -> ViscousVars {
    let zeta = |b: &mut ModelBuilder, mode: &str| {
        b.real(&format!("{v}.viscous.zeta{mode}"))
            .parameter(0.0)
            .range(0.0, 10.0)
            .desc(&format!(
                "hydro.model = 2: linear viscous {} damping ratio on top of the database's radiation (0 = radiation alone)",
                mode.to_lowercase()
            ))
            .add()
    };
    let (zeta_heave, zeta_pitch) = (zeta(b, "Heave"), zeta(b, "Pitch"));
    let quadratic = ["surge", "sway", "heave", "roll", "pitch", "yaw"].map(|m| {
        let unit = if ["roll", "pitch", "yaw"].contains(&m) { "N.m.s2/rad2" } else { "N.s2/m2" };
        b.real(&format!("{v}.viscous.quadratic.{m}"))
            .parameter(0.0)
            .unit(unit)
            .range(0.0, 1e12)
            .desc(&format!("quadratic {m} damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)"))
            .add()
    });
    ViscousVars { zeta_heave, zeta_pitch, quadratic }
}

/// The joint springs' inputs, per vessel [Sea Base, T-Craft] and axis [roll, pitch, yaw].
pub struct JointSpringVars {
    pub k: [[RealVar; 3]; 2],
    pub c: [[RealVar; 3]; 2],
}

fmi2_export::declare_variables! {
    /// Every variable of the ShipRampShip FMU, once, in value-reference order.
    pub struct Vars(b) {
        case: IntVar = b.int("jointCase").parameter(1).range(1.0, 3.0).desc("joints at both ramp ends: 1 = pitch, 2 = pitch-roll, 3 = \
            pitch-roll-yaw").add(),
        wave_model: IntVar = b.int("wave.model").parameter(1).range(1.0, 3.0).desc("1 = regular, 2 = Saelid filter on white noise, 3 = JONSWAP \
            spectrum").add(),
        seed: IntVar = b.int("wave.seed").parameter(1).min(0.0).desc("seed of the random sea (models 2 and 3)").add(),
        hs: RealVar = b
        .real("wave.Hs")
        .parameter(1.88)
        .unit("m")
        .range(0.01, 20.0)
        .desc("significant wave height of the design sea; the stochastic seas scale with wave.amplitude / (Hs/2)")
        .add(),
        tp: RealVar = b.real("wave.Tp").parameter(8.8).unit("s").range(1.0, 30.0).desc("peak period of the spectrum (model 3)").add(),
        gamma: RealVar = b.real("wave.gamma").parameter(3.3).range(1.0, 10.0).desc("JONSWAP peakedness (1 = Pierson-Moskowitz), model 3").add(),
        components: IntVar = b.int("wave.components").parameter(64).range(1.0, crate::waves::MAX_COMPONENTS as f64).desc("number of spectral \
            components (model 3, and model 2 with wave.saelid.realisation = 1)").add(),
        lambda: RealVar = b.real("wave.saelid.lambda").parameter(0.257).range(1e-3, 0.999).desc("damping of the Saelid filter (model 2)").add(),
        sigma: RealVar = b
        .real("wave.saelid.sigma")
        .parameter(0.6655)
        .range(0.0, 10.0)
        .desc("intensity of the Saelid filter, K_w = 2 lambda w0 sigma (model 2); w0 = wave.frequency at initialization")
        .add(),
        noise_dt: RealVar = b
        .real("wave.noiseInterval")
        .parameter(0.05)
        .unit("s")
        .range(1e-3, 10.0)
        .desc("the white noise is held over intervals of this length (model 2 with wave.saelid.realisation = 2)")
        .add(),
        saelid_realisation: IntVar = b
        .int("wave.saelid.realisation")
        .parameter(1)
        .range(1.0, 2.0)
        .desc("how the Saelid sea is made (model 2): 1 = wave.components components of the filter's spectrum, each loading the vessels at its \
            own frequency (the default); 2 = the paper's filter on white noise as one component at w0 (its quadrature part drives surge, sway \
            and yaw at low frequency, and its phase delay between the vessels is w0's at every frequency)")
        .add(),
        hulls: [HullVars; 2] = {
            // Declared T-Craft first, stored per vessel [Sea Base, T-Craft].
            let tcraft = hull_vars(b, "tcraft", &PlantParams::default().t_craft, "T-Craft");
            [hull_vars(b, "seabase", &PlantParams::default().sea_base, "Sea Base"), tcraft]
        },
        viscous: [ViscousVars; 2] = {
            let tcraft = viscous_vars(b, "tcraft");
            [viscous_vars(b, "seabase"), tcraft]
        },
        sb_yaw_period: RealVar = b.real("seabase.yawPeriod").parameter(PlantParams::default().sb_yaw_period).unit("s").range(1.0, 1e6)
            .desc("period of the Sea Base's weak yaw spring").add(),
        density: RealVar = b.real("water.density").parameter(PlantParams::default().sea_base.density).unit("kg/m3").range(500.0, 2000.0)
            .desc("sea water density").add(),
        ramp_width: RealVar = b.real("ramp.width").parameter(PlantParams::default().ramp.width).unit("m").range(0.1, 100.0).desc("ramp width").add(),
        ramp_mpl: RealVar = b.real("ramp.massPerLength").parameter(PlantParams::default().ramp.mass_per_length).unit("kg/m")
            .range(1.0, 1e6).desc("ramp mass per metre of length").add(),
        ramp_thickness: RealVar = b.real("ramp.thickness").parameter(PlantParams::default().ramp.thickness).unit("m").range(0.01, 10.0)
            .desc("ramp thickness").add(),
        ramp_initial: RealVar = b.real("ramp.initialLength").parameter(PlantParams::default().initial_length).unit("m").range(2.0, 30.0)
            .desc("ramp length at the start").add(),
        ramp_min: RealVar = b.real("ramp.minLength").parameter(PlantParams::default().ramp_actuator.min).unit("m").range(0.5, 100.0)
            .desc("shortest ramp").add(),
        ramp_max: RealVar = b.real("ramp.maxLength").parameter(PlantParams::default().ramp_actuator.max).unit("m").range(0.5, 100.0)
            .desc("longest ramp").add(),
        ramp_tau: RealVar = b
        .real("ramp.timeConstant")
        .parameter(PlantParams::default().ramp_actuator.tau)
        .unit("s")
        .range(1e-3, 1e4)
        .desc("time constant of the ramp-length actuator")
        .add(),
        ramp_rate: RealVar = b.real("ramp.maxRate").parameter(PlantParams::default().ramp_actuator.max_rate).unit("m/s").range(1e-6, 100.0)
            .desc("fastest ramp extension").add(),
        heading_initial: RealVar = b
        .real("heading.initial")
        .parameter(PlantParams::default().initial_heading)
        .unit("rad")
        .range(-3.2, 3.2)
        .desc("wave heading at the start (default 45 deg): 0 = waves from the T-Craft toward the Sea Base, toward both bows (following seas), \
            pi/2 = beam seas; the heading then follows cmd.heading through its actuator, so for a fixed heading give both the same value")
        .add(),
        heading_tau: RealVar = b
        .real("heading.timeConstant")
        .parameter(PlantParams::default().heading_actuator.tau)
        .unit("s")
        .range(1e-3, 1e5)
        .desc("time constant of turning the pair in the waves")
        .add(),
        heading_rate: RealVar = b.real("heading.maxRate").parameter(PlantParams::default().heading_actuator.max_rate).unit("rad/s")
            .range(1e-6, 10.0).desc("fastest turn").add(),
        max_step: RealVar = b
        .real("solver.maxStep")
        .parameter(PlantParams::default().max_step)
        .unit("s")
        .range(1e-4, 1.0)
        .desc("largest internal RK4 step (shortened automatically for stiff joint springs)")
        .add(),
        max_angle: RealVar = b
        .real("solver.maxAngle")
        .parameter(PlantParams::default().max_angle)
        .unit("rad")
        .range(0.05, 1.5)
        .desc("a vessel roll or pitch beyond this is reported as divergence")
        .add(),
        wave_loads: IntVar = b
        .int("solver.waveLoads")
        .parameter(2)
        .range(1.0, 2.0)
        .desc("loads of a spectral sea: 1 = every component at every right-hand side, 2 = expanded once per internal step about each hull's pose \
            (within 1e-6 of 1; the default)")
        .add(),
        split_roll: BoolVar = b
        .boolean("solver.splitRoll")
        .parameter(true)
        .desc("where the joints' roll springs would shorten the internal step, apply them as half-step kicks around each RK4 step instead (the \
            impulse method; the ramp's roll about its own axis)")
        .add(),
        damping: BoolVar = b.boolean("hydro.damping").parameter(true).desc("linear hydrodynamic damping on (off only for energy checks; with \
            hydro.model = 2, the viscous roll and drift damping)").add(),
        hydro_model: IntVar = b
        .int("hydro.model")
        .parameter(1)
        .range(1.0, 2.0)
        .desc("hydrodynamics: 1 = the paper's (constant added mass, damping ratios, Froude-Krylov loads); 2 = seakeeping from a boundary-element \
            database (A-infinity, radiation memory, Froude-Krylov plus diffraction)")
        .add(),
        databases: [StrVar; 2] = [
            b.string("hydro.seabase.database")
                .parameter("")
                .file()
                .desc("hydro.model = 2: the Sea Base's database file (python -m rampcraft hydrodb); empty = resources/sea-base.json of this FMU")
                .add(),
            b.string("hydro.tcraft.database")
                .parameter("")
                .file()
                .desc("hydro.model = 2: the T-Craft's database file; empty = resources/t-craft.json of this FMU")
                .add(),
        ],
        detached: BoolVar = b
        .boolean("ramp.detached")
        .parameter(false)
        .desc("float each vessel alone, without the ramp and its weight (for response amplitude operators and free decay)")
        .add(),
        sk_enabled: BoolVar = b
        .boolean("tcraft.stationKeeping")
        .parameter(StationKeeping::default().enabled)
        .desc("hold the T-Craft on station in surge, sway and yaw with spring-dampers (a dynamic-positioning loop); off = the paper's free T-Craft \
            held only by the ramp")
        .add(),
        /// T-Craft station keeping: (period, damping ratio) of surge, sway, yaw.
        sk: [[RealVar; 2]; 3] = {
            let mut sk = [[RealVar(0); 2]; 3];
            for (a, axis) in ["surge", "sway", "yaw"].iter().enumerate() {
        sk[a][0] = b
            .real(&format!("tcraft.stationKeeping.{axis}.period"))
            .parameter(StationKeeping::default().period[a])
            .unit("s")
            .range(1.0, 1e5)
            .desc(&format!("undamped natural period of the T-Craft's station keeping in {axis} (on its mass with added mass)"))
            .add();
        sk[a][1] = b
            .real(&format!("tcraft.stationKeeping.{axis}.dampingRatio"))
            .parameter(StationKeeping::default().zeta[a])
            .range(0.0, 10.0)
            .desc(&format!("damping ratio of the T-Craft's station keeping in {axis}"))
            .add();
    }
            sk
        },
        amplitude: RealVar = b
        .real("wave.amplitude")
        .input(Inputs::default().amplitude)
        .unit("m")
        .range(0.0, 20.0)
        .desc("regular-wave amplitude; for models 2 and 3 the sea's Hs/2 (scales the design sea)")
        .add(),
        frequency: RealVar = b
        .real("wave.frequency")
        .input(Inputs::default().omega)
        .unit("rad/s")
        .range(0.05, 10.0)
        .desc("regular-wave frequency; for model 2 the modal frequency (read at initialization)")
        .add(),
        cmd_length: RealVar = b
        .real("cmd.rampLength")
        .input(Inputs::default().cmd_length)
        .unit("m")
        .range(0.5, 100.0)
        .desc("commanded ramp length (held within ramp.minLength..maxLength)")
        .add(),
        cmd_heading: RealVar = b.real("cmd.heading").input(Inputs::default().cmd_heading).unit("rad").range(-3.2, 3.2).desc("commanded wave \
            heading (as heading.initial: 0 = waves from the T-Craft toward the Sea Base, following seas; pi/2 = beam seas); the heading moves \
            from heading.initial toward it through its actuator (heading.timeConstant), so set heading.initial too for a heading from the start").add(),
        /// Joint spring-damper inputs, per vessel [Sea Base, T-Craft] and axis [roll, pitch, yaw].
        joint_springs: JointSpringVars = {
            let (mut k, mut c) = ([[RealVar(0); 3]; 2], [[RealVar(0); 3]; 2]);
            for &(e, end) in &ENDS {
        for &a in &[1usize, 0, 2] {
            let axis = AXES[a];
            k[e][a] = b
                .real(&format!("joint.{end}.{axis}.k"))
                .input(MINIMUM_SPRINGS[e].k[a])
                .unit("N.m/rad")
                .range(0.0, 1e12)
                .desc(&format!("{axis} spring of the {end} joint (ignored where the joint case locks the axis; roll and yaw start at the paper's \
                    minimum springs, which keep the ramp upright)"))
                .add();
            c[e][a] = b
                .real(&format!("joint.{end}.{axis}.c"))
                .input(0.0)
                .unit("N.m.s/rad")
                .range(0.0, 1e9)
                .desc(&format!("{axis} damper of the {end} joint"))
                .add();
        }
    }
            JointSpringVars { k, c }
        },
        fin: RealVar = b.real("fin.torque").input(0.0).unit("N.m").desc("commanded fin torque about the T-Craft's y axis (positive lowers its bow); \
            the fins make it as far as their lift allows (fin.appliedTorque)").add(),
        fin_params: [RealVar; 5] = {
            let d = crate::plant::Fins::default();
            [
                b.real("fin.flowSpeed").parameter(d.flow_speed).unit("m/s").range(0.0, 50.0).desc("flow speed past the fins (forward \
                    speed or current); \
                    0 = no flow, no lift").add(),
                b.real("fin.area").parameter(d.area).unit("m2").range(0.0, 1e4).desc("fin area (all fins)").add(),
                b.real("fin.lever").parameter(d.lever).unit("m").range(0.0, 1e3).desc("lever arm of the fin force about the T-Craft's centre").add(),
                b.real("fin.liftSlope").parameter(d.lift_slope).unit("1/rad").range(0.0, 20.0).desc("fin lift slope dC_L/dalpha (2 pi: \
                    thin aerofoil)").add(),
                b.real("fin.stallAngle").parameter(d.stall_angle).unit("rad").range(0.0, 1.5).desc("fin angle of the most lift").add(),
            ]
        },
        fin_applied: RealVar = b.real("fin.appliedTorque").output().unit("N.m").desc("fin torque the fins make: the command, or the torque at stall \
            (0 without flow)").add(),
        fin_angle: RealVar = b.real("fin.angle").output().unit("rad").desc("fin angle the applied torque needs").add(),
        ramp_att: [RealVar; 3] = [
        b.real("ramp.roll").output().unit("rad").desc("ramp roll in the world (ZYX Euler)").add(),
        b.real("ramp.pitch").output().unit("rad").desc("ramp pitch in the world (ZYX Euler), positive lowers the Sea Base end").add(),
        b.real("ramp.yaw").output().unit("rad").desc("ramp yaw in the world (ZYX Euler)").add(),
    ],
        /// Per vessel [Sea Base, T-Craft], per axis [roll, pitch, yaw].
        joint_angle: [[RealVar; 3]; 2] = {
            let mut joint_angle = [[RealVar(0); 3]; 2];
            for &(e, end) in &ENDS {
        for &a in &[1usize, 0, 2] {
            let axis = AXES[a];
            joint_angle[e][a] = b
                .real(&format!("joint.{end}.{axis}"))
                .output()
                .unit("rad")
                .desc(&format!("{axis} of the ramp relative to the {end} vessel (a locked axis reads its residual)"))
                .add();
        }
    }
            joint_angle
        },
        joint_torque: [[RealVar; 3]; 2] = {
            let mut joint_torque = [[RealVar(0); 3]; 2];
            for &(e, end) in &ENDS {
        for &a in &[1usize, 0, 2] {
            let axis = AXES[a];
            joint_torque[e][a] = b
                .real(&format!("joint.{end}.{axis}.torque"))
                .output()
                .unit("N.m")
                .desc(&format!("spring-damper torque on the {end} {axis} axis"))
                .add();
        }
    }
            joint_torque
        },
        vessels: [VesselOut; 2] = {
            // Declared T-Craft first, stored per vessel [Sea Base, T-Craft].
            let tcraft = vessel_out(b, "tcraft");
            [vessel_out(b, "seabase"), tcraft]
        },
        tc_surge: RealVar = b.real("tcraft.surge").output().unit("m").desc("T-Craft surge about its rest position").add(),
        tc_sway: RealVar = b.real("tcraft.sway").output().unit("m").desc("T-Craft sway").add(),
        delta_heave: RealVar = b.real("deltaHeave").output().unit("m").desc("tcraft.z - seabase.z").add(),
        attach_z: [RealVar; 2] = {
            let tc = b.real("attach.tc.z").output().unit("m").desc("height of the T-Craft joint point").add();
            [b.real("attach.sb.z").output().unit("m").desc("height of the Sea Base joint point").add(), tc]
        },
        attach_dz: RealVar = b.real("attach.dz").output().unit("m").desc("attach.tc.z - attach.sb.z").add(),
        attach_dz_rate: RealVar = b.real("attach.dzRate").output().unit("m/s").desc("rate of attach.dz").add(),
        length: RealVar = b.real("ramp.length").output().unit("m").desc("actual ramp length after its actuator").add(),
        heading: RealVar = b.real("heading").output().unit("rad").desc("actual wave heading after its actuator").add(),
        elevation: [RealVar; 2] = {
            let tc = b.real("wave.elevation.tc").output().unit("m").desc("wave elevation at the T-Craft's centre").add();
            [b.real("wave.elevation.sb").output().unit("m").desc("wave elevation at the Sea Base's centre").add(), tc]
        },
        energy: RealVar = b.real("energy").output().unit("J").desc("mechanical energy: kinetic with added mass, hydrostatic, springs, ramp \
            gravity").add(),
        constraint_error: RealVar = b.real("constraintError").output().unit("m").desc("largest joint constraint residual").add(),
        // Last, so that it moves no other variable's value reference.
        roll_axis: IntVar = b.int("joint.rollAxis").parameter(1).range(1.0, 2.0).desc("pitch-roll joints (jointCase = 2): 1 = pitch pin in \
            the vessel, the roll axis the ramp's own x axis, tilting with the hinge pitch; 2 = the cross turned, roll pin in the vessel (its x \
            axis, level) and pitch pin in the ramp (a diagnostic)").add(),
        wave_pose: IntVar = b.int("hydro.wavePose").parameter(1).range(1.0, 3.0).desc("where each hull's wave loads are evaluated: 1 = its \
            current position and yaw; 2 = its rest position and yaw 0, as the linear model has them; 3 = its rest position with its current \
            yaw (2 and 3 are diagnostics: they remove the loads' dependence on the motion)").add(),
        attach_rate: [RealVar; 2] = {
            let tc = b.real("attach.tc.zRate").output().unit("m/s").desc("vertical velocity of the T-Craft joint point (absolute)").add();
            [b.real("attach.sb.zRate").output().unit("m/s").desc("vertical velocity of the Sea Base joint point (absolute)").add(), tc]
        },
        attach_acc: [RealVar; 2] = {
            let tc = b.real("attach.tc.zAcc").output().on_demand().unit("m/s2").desc("vertical acceleration of the T-Craft joint point (absolute)").add();
            [b.real("attach.sb.zAcc").output().on_demand().unit("m/s2").desc("vertical acceleration of the Sea Base joint point (absolute)").add(), tc]
        },
        attach_dz_acc: RealVar = b.real("attach.dzAcc").output().on_demand().unit("m/s2").desc("rate of attach.dzRate: attach.tc.zAcc - attach.sb.zAcc").add(),
        spreading: RealVar = b
        .real("wave.spreading")
        .parameter(0.0)
        .range(0.0, 100.0)
        .desc("directional spreading s of the spectral seas (model 3, and model 2 with wave.saelid.realisation = 1): each component travels \
            at its own direction off the heading, D(theta) ~ cos^2s(theta/2); 0 = long-crested (the default), 2 a wide sea, 10 a narrow one")
        .add(),
        second_order: IntVar = b.int("hydro.secondOrder").parameter(0).range(0.0, 2.0).desc("second-order wave loads with hydro.model = 2: \
            0 = those the nonlinear terms make (loads at the hulls' current pose, in their body axes, and the added mass's Munk terms; no \
            drift); 1 = mean and slow wave drift from potential flow (the databases' drift forms on the coupled linear motions, Newman's \
            approximation) with the first-order loads at the rest pose; 2 = as 1 without the drift (a diagnostic)").add(),
        drift: [[RealVar; 3]; 2] = [drift_vars(b, "seabase", "Sea Base"), drift_vars(b, "tcraft", "T-Craft")],
        /// The T-Craft's thruster loads (surge, sway, yaw), body axes, at its centre of gravity.
        thrust: [RealVar; 3] = [
            b.real("tcraft.thrust.surge").input(0.0).unit("N").range(-1e9, 1e9).desc("thruster force on the T-Craft along its x axis \
                (forward), at its centre of gravity").add(),
            b.real("tcraft.thrust.sway").input(0.0).unit("N").range(-1e9, 1e9).desc("thruster force on the T-Craft along its y axis \
                (to port), at its centre of gravity").add(),
            b.real("tcraft.thrust.yaw").input(0.0).unit("N.m").range(-1e11, 1e11).desc("thruster moment on the T-Craft about its z axis \
                (up; positive turns the bow to port)").add(),
        ],
    }
}

/// The wave drift load outputs of one vessel (`hydro.secondOrder = 1`).
fn drift_vars(b: &mut ModelBuilder, v: &str, name: &str) -> [RealVar; 3] {
    let what = ["surge force", "sway force", "yaw moment"];
    let unit = ["N", "N", "N.m"];
    std::array::from_fn(|i| {
        b.real(&format!("{v}.drift.{}", ["surge", "sway", "yaw"][i]))
            .output()
            .unit(unit[i])
            .desc(&format!(
                "wave drift {} on the {name} (mean and slow, body axes; 0 unless hydro.secondOrder = 1)",
                what[i]
            ))
            .add()
    })
}

/// The joint ends in declaration (value reference) order, with their vessel index.
pub const ENDS: [(usize, &str); 2] = [(T_CRAFT, "tc"), (SEA_BASE, "sb")];
pub const AXES: [&str; 3] = ["roll", "pitch", "yaw"];

pub fn vessel_out(b: &mut ModelBuilder, v: &str) -> VesselOut {
    VesselOut {
        heave: b
            .real(&format!("{v}.heave"))
            .output()
            .unit("m")
            .desc("heave of the centre of gravity about its unloaded rest, up")
            .add(),
        z: b.real(&format!("{v}.z"))
            .output()
            .unit("m")
            .desc("absolute height of the centre of gravity")
            .add(),
        attitude: [
            b.real(&format!("{v}.roll"))
                .output()
                .unit("rad")
                .desc("roll (ZYX Euler), positive lowers starboard")
                .add(),
            b.real(&format!("{v}.pitch"))
                .output()
                .unit("rad")
                .desc("pitch (ZYX Euler), positive lowers the bow")
                .add(),
            b.real(&format!("{v}.yaw"))
                .output()
                .unit("rad")
                .desc("yaw (ZYX Euler), positive turns the bow to port")
                .add(),
        ],
        heave_rate: b
            .real(&format!("{v}.heaveRate"))
            .output()
            .unit("m/s")
            .desc("vertical velocity of the centre of gravity")
            .add(),
        roll_rate: b.real(&format!("{v}.rollRate")).output().unit("rad/s").desc("roll rate").add(),
        pitch_rate: b
            .real(&format!("{v}.pitchRate"))
            .output()
            .unit("rad/s")
            .desc("pitch rate")
            .add(),
    }
}
