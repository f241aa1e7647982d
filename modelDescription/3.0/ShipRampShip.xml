<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ShipRampShip" instantiationToken="{176702cf-da33-541b-bc9e-59393a4cc501}" description="Sea Base and T-Craft (half-cylinder hulls) joined by a ramp, in regular or irregular long-crested waves" generationTool="ramp-craft fmi3-export 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="ShipRampShip" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N.s2/m2"><BaseUnit kg="1" m="-1"/></Unit>
    <Unit name="N.m.s2/rad2"><BaseUnit kg="1" m="2" rad="-2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="kg/m"><BaseUnit kg="1" m="-1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="1/rad"><BaseUnit rad="-1"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <StringType name="File" description="a path to a file; a master resolves a relative path against the file that gives the value"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Messages of calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi3Fatal"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi3Warning or fmi3Discard"/>
    <Category name="logEvents" description="Model events: initialization, termination requests"/>
    <Category name="logCalls" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="600.0" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Int32 name="jointCase" valueReference="0" description="joints at both ramp ends: 1 = pitch, 2 = pitch-roll, 3 = pitch-roll-yaw" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Int32 name="wave.model" valueReference="1" description="1 = regular, 2 = Saelid filter on white noise, 3 = JONSWAP spectrum" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Int32 name="wave.seed" valueReference="2" description="seed of the random sea (models 2 and 3)" causality="parameter" variability="fixed" initial="exact" min="0" start="1"/>
    <Float64 name="wave.Hs" valueReference="3" description="significant wave height of the design sea; the stochastic seas scale with wave.amplitude / (Hs/2)" causality="parameter" variability="fixed" initial="exact" min="0.01" max="20.0" unit="m" start="1.88"/>
    <Float64 name="wave.Tp" valueReference="4" description="peak period of the spectrum (model 3)" causality="parameter" variability="fixed" initial="exact" min="1.0" max="30.0" unit="s" start="8.8"/>
    <Float64 name="wave.gamma" valueReference="5" description="JONSWAP peakedness (1 = Pierson-Moskowitz), model 3" causality="parameter" variability="fixed" initial="exact" min="1.0" max="10.0" start="3.3"/>
    <Int32 name="wave.components" valueReference="6" description="number of spectral components (model 3, and model 2 with wave.saelid.realisation = 1)" causality="parameter" variability="fixed" initial="exact" min="1" max="128" start="64"/>
    <Float64 name="wave.saelid.lambda" valueReference="7" description="damping of the Saelid filter (model 2)" causality="parameter" variability="fixed" initial="exact" min="0.001" max="0.999" start="0.257"/>
    <Float64 name="wave.saelid.sigma" valueReference="8" description="intensity of the Saelid filter, K_w = 2 lambda w0 sigma (model 2); w0 = wave.frequency at initialization" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.6655"/>
    <Float64 name="wave.noiseInterval" valueReference="9" description="the white noise is held over intervals of this length (model 2 with wave.saelid.realisation = 2)" causality="parameter" variability="fixed" initial="exact" min="0.001" max="10.0" unit="s" start="0.05"/>
    <Int32 name="wave.saelid.realisation" valueReference="10" description="how the Saelid sea is made (model 2): 1 = wave.components components of the filter's spectrum, each loading the vessels at its own frequency (the default); 2 = the paper's filter on white noise as one component at w0 (its quadrature part drives surge, sway and yaw at low frequency, and its phase delay between the vessels is w0's at every frequency)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="tcraft.length" valueReference="11" description="length of the T-Craft" causality="parameter" variability="fixed" initial="exact" min="1.0" max="1000.0" unit="m" start="40.0"/>
    <Float64 name="tcraft.radius" valueReference="12" description="radius of the T-Craft's half-cylinder hull" causality="parameter" variability="fixed" initial="exact" min="0.1" max="100.0" unit="m" start="6.0"/>
    <Float64 name="tcraft.freeboard" valueReference="13" description="deck height above the waterline (moves the joint point)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="50.0" unit="m" start="0.0"/>
    <Float64 name="tcraft.zetaHeave" valueReference="14" description="heave damping ratio" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.2"/>
    <Float64 name="tcraft.zetaRoll" valueReference="15" description="roll damping ratio" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.1"/>
    <Float64 name="tcraft.zetaPitch" valueReference="16" description="pitch damping ratio" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.2"/>
    <Float64 name="tcraft.driftTime" valueReference="17" description="surge, sway and yaw damping time: D = (M + A)/T_d" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1000000000.0" unit="s" start="100.0"/>
    <Float64 name="seabase.length" valueReference="18" description="length of the Sea Base" causality="parameter" variability="fixed" initial="exact" min="1.0" max="1000.0" unit="m" start="200.0"/>
    <Float64 name="seabase.radius" valueReference="19" description="radius of the Sea Base's half-cylinder hull" causality="parameter" variability="fixed" initial="exact" min="0.1" max="100.0" unit="m" start="16.0"/>
    <Float64 name="seabase.freeboard" valueReference="20" description="deck height above the waterline (moves the joint point)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="50.0" unit="m" start="0.0"/>
    <Float64 name="seabase.zetaHeave" valueReference="21" description="heave damping ratio" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.2"/>
    <Float64 name="seabase.zetaRoll" valueReference="22" description="roll damping ratio" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.1"/>
    <Float64 name="seabase.zetaPitch" valueReference="23" description="pitch damping ratio" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.2"/>
    <Float64 name="seabase.driftTime" valueReference="24" description="surge, sway and yaw damping time: D = (M + A)/T_d" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1000000000.0" unit="s" start="100.0"/>
    <Float64 name="tcraft.viscous.zetaHeave" valueReference="25" description="hydro.model = 2: linear viscous heave damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="tcraft.viscous.zetaPitch" valueReference="26" description="hydro.model = 2: linear viscous pitch damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="tcraft.viscous.quadratic.surge" valueReference="27" description="quadratic surge damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.s2/m2" start="0.0"/>
    <Float64 name="tcraft.viscous.quadratic.sway" valueReference="28" description="quadratic sway damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.s2/m2" start="0.0"/>
    <Float64 name="tcraft.viscous.quadratic.heave" valueReference="29" description="quadratic heave damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.s2/m2" start="0.0"/>
    <Float64 name="tcraft.viscous.quadratic.roll" valueReference="30" description="quadratic roll damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.m.s2/rad2" start="0.0"/>
    <Float64 name="tcraft.viscous.quadratic.pitch" valueReference="31" description="quadratic pitch damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.m.s2/rad2" start="0.0"/>
    <Float64 name="tcraft.viscous.quadratic.yaw" valueReference="32" description="quadratic yaw damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.m.s2/rad2" start="0.0"/>
    <Float64 name="seabase.viscous.zetaHeave" valueReference="33" description="hydro.model = 2: linear viscous heave damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="seabase.viscous.zetaPitch" valueReference="34" description="hydro.model = 2: linear viscous pitch damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="seabase.viscous.quadratic.surge" valueReference="35" description="quadratic surge damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.s2/m2" start="0.0"/>
    <Float64 name="seabase.viscous.quadratic.sway" valueReference="36" description="quadratic sway damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.s2/m2" start="0.0"/>
    <Float64 name="seabase.viscous.quadratic.heave" valueReference="37" description="quadratic heave damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.s2/m2" start="0.0"/>
    <Float64 name="seabase.viscous.quadratic.roll" valueReference="38" description="quadratic roll damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.m.s2/rad2" start="0.0"/>
    <Float64 name="seabase.viscous.quadratic.pitch" valueReference="39" description="quadratic pitch damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.m.s2/rad2" start="0.0"/>
    <Float64 name="seabase.viscous.quadratic.yaw" valueReference="40" description="quadratic yaw damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000000000.0" unit="N.m.s2/rad2" start="0.0"/>
    <Float64 name="seabase.yawPeriod" valueReference="41" description="period of the Sea Base's weak yaw spring" causality="parameter" variability="fixed" initial="exact" min="1.0" max="1000000.0" unit="s" start="300.0"/>
    <Float64 name="water.density" valueReference="42" description="sea water density" causality="parameter" variability="fixed" initial="exact" min="500.0" max="2000.0" unit="kg/m3" start="1025.0"/>
    <Float64 name="ramp.width" valueReference="43" description="ramp width" causality="parameter" variability="fixed" initial="exact" min="0.1" max="100.0" unit="m" start="6.0"/>
    <Float64 name="ramp.massPerLength" valueReference="44" description="ramp mass per metre of length" causality="parameter" variability="fixed" initial="exact" min="1.0" max="1000000.0" unit="kg/m" start="2000.0"/>
    <Float64 name="ramp.thickness" valueReference="45" description="ramp thickness" causality="parameter" variability="fixed" initial="exact" min="0.01" max="10.0" unit="m" start="0.5"/>
    <Float64 name="ramp.initialLength" valueReference="46" description="ramp length at the start" causality="parameter" variability="fixed" initial="exact" min="2.0" max="30.0" unit="m" start="5.0"/>
    <Float64 name="ramp.minLength" valueReference="47" description="shortest ramp" causality="parameter" variability="fixed" initial="exact" min="0.5" max="100.0" unit="m" start="2.0"/>
    <Float64 name="ramp.maxLength" valueReference="48" description="longest ramp" causality="parameter" variability="fixed" initial="exact" min="0.5" max="100.0" unit="m" start="30.0"/>
    <Float64 name="ramp.timeConstant" valueReference="49" description="time constant of the ramp-length actuator" causality="parameter" variability="fixed" initial="exact" min="0.001" max="10000.0" unit="s" start="5.0"/>
    <Float64 name="ramp.maxRate" valueReference="50" description="fastest ramp extension" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="100.0" unit="m/s" start="0.5"/>
    <Float64 name="heading.initial" valueReference="51" description="wave heading at the start (default 45 deg): 0 = waves from the T-Craft toward the Sea Base, toward both bows (following seas), pi/2 = beam seas; the heading then follows cmd.heading through its actuator, so for a fixed heading give both the same value" causality="parameter" variability="fixed" initial="exact" min="-3.2" max="3.2" unit="rad" displayUnit="deg" start="0.7853981633974483"/>
    <Float64 name="heading.timeConstant" valueReference="52" description="time constant of turning the pair in the waves" causality="parameter" variability="fixed" initial="exact" min="0.001" max="100000.0" unit="s" start="20.0"/>
    <Float64 name="heading.maxRate" valueReference="53" description="fastest turn" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="10.0" unit="rad/s" start="0.008726646259971648"/>
    <Float64 name="solver.maxStep" valueReference="54" description="largest internal RK4 step (shortened automatically for stiff joint springs)" causality="parameter" variability="fixed" initial="exact" min="0.0001" max="1.0" unit="s" start="0.1"/>
    <Float64 name="solver.maxAngle" valueReference="55" description="a vessel roll or pitch beyond this is reported as divergence" causality="parameter" variability="fixed" initial="exact" min="0.05" max="1.5" unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    <Int32 name="solver.waveLoads" valueReference="56" description="loads of a spectral sea: 1 = every component at every right-hand side, 2 = expanded once per internal step about each hull's pose (within 1e-6 of 1; the default)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="2"/>
    <Boolean name="solver.splitRoll" valueReference="57" description="where the joints' roll springs would shorten the internal step, apply them as half-step kicks around each RK4 step instead (the impulse method; the ramp's roll about its own axis)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="hydro.damping" valueReference="58" description="linear hydrodynamic damping on (off only for energy checks; with hydro.model = 2, the viscous roll and drift damping)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="hydro.model" valueReference="59" description="hydrodynamics: 1 = the paper's (constant added mass, damping ratios, Froude-Krylov loads); 2 = seakeeping from a boundary-element database (A-infinity, radiation memory, Froude-Krylov plus diffraction)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <String name="hydro.seabase.database" valueReference="60" description="hydro.model = 2: the Sea Base's database file (python -m rampcraft hydrodb); empty = resources/sea-base.json of this FMU" causality="parameter" variability="fixed" declaredType="File" initial="exact">
      <Start value=""/>
    </String>
    <String name="hydro.tcraft.database" valueReference="61" description="hydro.model = 2: the T-Craft's database file; empty = resources/t-craft.json of this FMU" causality="parameter" variability="fixed" declaredType="File" initial="exact">
      <Start value=""/>
    </String>
    <Boolean name="ramp.detached" valueReference="62" description="float each vessel alone, without the ramp and its weight (for response amplitude operators and free decay)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="tcraft.stationKeeping" valueReference="63" description="hold the T-Craft on station in surge, sway and yaw with spring-dampers (a dynamic-positioning loop); off = the paper's free T-Craft held only by the ramp" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="tcraft.stationKeeping.surge.period" valueReference="64" description="undamped natural period of the T-Craft's station keeping in surge (on its mass with added mass)" causality="parameter" variability="fixed" initial="exact" min="1.0" max="100000.0" unit="s" start="100.0"/>
    <Float64 name="tcraft.stationKeeping.surge.dampingRatio" valueReference="65" description="damping ratio of the T-Craft's station keeping in surge" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.7"/>
    <Float64 name="tcraft.stationKeeping.sway.period" valueReference="66" description="undamped natural period of the T-Craft's station keeping in sway (on its mass with added mass)" causality="parameter" variability="fixed" initial="exact" min="1.0" max="100000.0" unit="s" start="100.0"/>
    <Float64 name="tcraft.stationKeeping.sway.dampingRatio" valueReference="67" description="damping ratio of the T-Craft's station keeping in sway" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.7"/>
    <Float64 name="tcraft.stationKeeping.yaw.period" valueReference="68" description="undamped natural period of the T-Craft's station keeping in yaw (on its mass with added mass)" causality="parameter" variability="fixed" initial="exact" min="1.0" max="100000.0" unit="s" start="100.0"/>
    <Float64 name="tcraft.stationKeeping.yaw.dampingRatio" valueReference="69" description="damping ratio of the T-Craft's station keeping in yaw" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="0.7"/>
    <Float64 name="wave.amplitude" valueReference="70" description="regular-wave amplitude; for models 2 and 3 the sea's Hs/2 (scales the design sea)" causality="input" variability="continuous" min="0.0" max="20.0" unit="m" start="0.94"/>
    <Float64 name="wave.frequency" valueReference="71" description="regular-wave frequency; for model 2 the modal frequency (read at initialization)" causality="input" variability="continuous" min="0.05" max="10.0" unit="rad/s" start="0.714"/>
    <Float64 name="cmd.rampLength" valueReference="72" description="commanded ramp length (held within ramp.minLength..maxLength)" causality="input" variability="continuous" min="0.5" max="100.0" unit="m" start="5.0"/>
    <Float64 name="cmd.heading" valueReference="73" description="commanded wave heading (as heading.initial: 0 = waves from the T-Craft toward the Sea Base, following seas; pi/2 = beam seas); the heading moves from heading.initial toward it through its actuator (heading.timeConstant), so set heading.initial too for a heading from the start" causality="input" variability="continuous" min="-3.2" max="3.2" unit="rad" displayUnit="deg" start="0.7853981633974483"/>
    <Float64 name="joint.tc.pitch.k" valueReference="74" description="pitch spring of the tc joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous" min="0.0" max="1000000000000.0" unit="N.m/rad" start="0.0"/>
    <Float64 name="joint.tc.pitch.c" valueReference="75" description="pitch damper of the tc joint" causality="input" variability="continuous" min="0.0" max="1000000000.0" unit="N.m.s/rad" start="0.0"/>
    <Float64 name="joint.tc.roll.k" valueReference="76" description="roll spring of the tc joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous" min="0.0" max="1000000000000.0" unit="N.m/rad" start="100.0"/>
    <Float64 name="joint.tc.roll.c" valueReference="77" description="roll damper of the tc joint" causality="input" variability="continuous" min="0.0" max="1000000000.0" unit="N.m.s/rad" start="0.0"/>
    <Float64 name="joint.tc.yaw.k" valueReference="78" description="yaw spring of the tc joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous" min="0.0" max="1000000000000.0" unit="N.m/rad" start="1000000.0"/>
    <Float64 name="joint.tc.yaw.c" valueReference="79" description="yaw damper of the tc joint" causality="input" variability="continuous" min="0.0" max="1000000000.0" unit="N.m.s/rad" start="0.0"/>
    <Float64 name="joint.sb.pitch.k" valueReference="80" description="pitch spring of the sb joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous" min="0.0" max="1000000000000.0" unit="N.m/rad" start="0.0"/>
    <Float64 name="joint.sb.pitch.c" valueReference="81" description="pitch damper of the sb joint" causality="input" variability="continuous" min="0.0" max="1000000000.0" unit="N.m.s/rad" start="0.0"/>
    <Float64 name="joint.sb.roll.k" valueReference="82" description="roll spring of the sb joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous" min="0.0" max="1000000000000.0" unit="N.m/rad" start="100000.0"/>
    <Float64 name="joint.sb.roll.c" valueReference="83" description="roll damper of the sb joint" causality="input" variability="continuous" min="0.0" max="1000000000.0" unit="N.m.s/rad" start="0.0"/>
    <Float64 name="joint.sb.yaw.k" valueReference="84" description="yaw spring of the sb joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous" min="0.0" max="1000000000000.0" unit="N.m/rad" start="1000000.0"/>
    <Float64 name="joint.sb.yaw.c" valueReference="85" description="yaw damper of the sb joint" causality="input" variability="continuous" min="0.0" max="1000000000.0" unit="N.m.s/rad" start="0.0"/>
    <Float64 name="fin.torque" valueReference="86" description="commanded fin torque about the T-Craft's y axis (positive lowers its bow); the fins make it as far as their lift allows (fin.appliedTorque)" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="fin.flowSpeed" valueReference="87" description="flow speed past the fins (forward speed or current); 0 = no flow, no lift" causality="parameter" variability="fixed" initial="exact" min="0.0" max="50.0" unit="m/s" start="10.0"/>
    <Float64 name="fin.area" valueReference="88" description="fin area (all fins)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10000.0" unit="m2" start="58.25"/>
    <Float64 name="fin.lever" valueReference="89" description="lever arm of the fin force about the T-Craft's centre" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000.0" unit="m" start="20.0"/>
    <Float64 name="fin.liftSlope" valueReference="90" description="fin lift slope dC_L/dalpha (2 pi: thin aerofoil)" causality="parameter" variability="fixed" initial="exact" min="0.0" max="20.0" unit="1/rad" start="6.283185307179586"/>
    <Float64 name="fin.stallAngle" valueReference="91" description="fin angle of the most lift" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1.5" unit="rad" displayUnit="deg" start="0.2617993877991494"/>
    <Float64 name="fin.appliedTorque" valueReference="92" description="fin torque the fins make: the command, or the torque at stall (0 without flow)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="fin.angle" valueReference="93" description="fin angle the applied torque needs" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="ramp.roll" valueReference="94" description="ramp roll in the world (ZYX Euler)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="ramp.pitch" valueReference="95" description="ramp pitch in the world (ZYX Euler), positive lowers the Sea Base end" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="ramp.yaw" valueReference="96" description="ramp yaw in the world (ZYX Euler)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.tc.pitch" valueReference="97" description="pitch of the ramp relative to the tc vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.tc.roll" valueReference="98" description="roll of the ramp relative to the tc vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.tc.yaw" valueReference="99" description="yaw of the ramp relative to the tc vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.sb.pitch" valueReference="100" description="pitch of the ramp relative to the sb vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.sb.roll" valueReference="101" description="roll of the ramp relative to the sb vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.sb.yaw" valueReference="102" description="yaw of the ramp relative to the sb vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="joint.tc.pitch.torque" valueReference="103" description="spring-damper torque on the tc pitch axis" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="joint.tc.roll.torque" valueReference="104" description="spring-damper torque on the tc roll axis" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="joint.tc.yaw.torque" valueReference="105" description="spring-damper torque on the tc yaw axis" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="joint.sb.pitch.torque" valueReference="106" description="spring-damper torque on the sb pitch axis" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="joint.sb.roll.torque" valueReference="107" description="spring-damper torque on the sb roll axis" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="joint.sb.yaw.torque" valueReference="108" description="spring-damper torque on the sb yaw axis" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tcraft.heave" valueReference="109" description="heave of the centre of gravity about its unloaded rest, up" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tcraft.z" valueReference="110" description="absolute height of the centre of gravity" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tcraft.roll" valueReference="111" description="roll (ZYX Euler), positive lowers starboard" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="tcraft.pitch" valueReference="112" description="pitch (ZYX Euler), positive lowers the bow" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="tcraft.yaw" valueReference="113" description="yaw (ZYX Euler), positive turns the bow to port" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="tcraft.heaveRate" valueReference="114" description="vertical velocity of the centre of gravity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="tcraft.rollRate" valueReference="115" description="roll rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="tcraft.pitchRate" valueReference="116" description="pitch rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="seabase.heave" valueReference="117" description="heave of the centre of gravity about its unloaded rest, up" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="seabase.z" valueReference="118" description="absolute height of the centre of gravity" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="seabase.roll" valueReference="119" description="roll (ZYX Euler), positive lowers starboard" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="seabase.pitch" valueReference="120" description="pitch (ZYX Euler), positive lowers the bow" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="seabase.yaw" valueReference="121" description="yaw (ZYX Euler), positive turns the bow to port" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="seabase.heaveRate" valueReference="122" description="vertical velocity of the centre of gravity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="seabase.rollRate" valueReference="123" description="roll rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="seabase.pitchRate" valueReference="124" description="pitch rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="tcraft.surge" valueReference="125" description="T-Craft surge about its rest position" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tcraft.sway" valueReference="126" description="T-Craft sway" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="deltaHeave" valueReference="127" description="tcraft.z - seabase.z" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="attach.tc.z" valueReference="128" description="height of the T-Craft joint point" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="attach.sb.z" valueReference="129" description="height of the Sea Base joint point" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="attach.dz" valueReference="130" description="attach.tc.z - attach.sb.z" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="attach.dzRate" valueReference="131" description="rate of attach.dz" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="ramp.length" valueReference="132" description="actual ramp length after its actuator" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="heading" valueReference="133" description="actual wave heading after its actuator" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="wave.elevation.tc" valueReference="134" description="wave elevation at the T-Craft's centre" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="wave.elevation.sb" valueReference="135" description="wave elevation at the Sea Base's centre" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="energy" valueReference="136" description="mechanical energy: kinetic with added mass, hydrostatic, springs, ramp gravity" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="constraintError" valueReference="137" description="largest joint constraint residual" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Int32 name="joint.rollAxis" valueReference="138" description="pitch-roll joints (jointCase = 2): 1 = pitch pin in the vessel, the roll axis the ramp's own x axis, tilting with the hinge pitch; 2 = the cross turned, roll pin in the vessel (its x axis, level) and pitch pin in the ramp (a diagnostic)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Int32 name="hydro.wavePose" valueReference="139" description="where each hull's wave loads are evaluated: 1 = its current position and yaw; 2 = its rest position and yaw 0, as the linear model has them; 3 = its rest position with its current yaw (2 and 3 are diagnostics: they remove the loads' dependence on the motion)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Float64 name="attach.tc.zRate" valueReference="140" description="vertical velocity of the T-Craft joint point (absolute)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="attach.sb.zRate" valueReference="141" description="vertical velocity of the Sea Base joint point (absolute)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="attach.tc.zAcc" valueReference="142" description="vertical acceleration of the T-Craft joint point (absolute)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="attach.sb.zAcc" valueReference="143" description="vertical acceleration of the Sea Base joint point (absolute)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="attach.dzAcc" valueReference="144" description="rate of attach.dzRate: attach.tc.zAcc - attach.sb.zAcc" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="wave.spreading" valueReference="145" description="directional spreading s of the spectral seas (model 3, and model 2 with wave.saelid.realisation = 1): each component travels at its own direction off the heading, D(theta) ~ cos^2s(theta/2); 0 = long-crested (the default), 2 a wide sea, 10 a narrow one" causality="parameter" variability="fixed" initial="exact" min="0.0" max="100.0" start="0.0"/>
    <Int32 name="hydro.secondOrder" valueReference="146" description="second-order wave loads with hydro.model = 2: 0 = those the nonlinear terms make (loads at the hulls' current pose, in their body axes, and the added mass's Munk terms; no drift); 1 = mean and slow wave drift from potential flow (the databases' drift forms on the coupled linear motions, Newman's approximation) with the first-order loads at the rest pose; 2 = as 1 without the drift (a diagnostic)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <Float64 name="seabase.drift.surge" valueReference="147" description="wave drift surge force on the Sea Base (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="seabase.drift.sway" valueReference="148" description="wave drift sway force on the Sea Base (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="seabase.drift.yaw" valueReference="149" description="wave drift yaw moment on the Sea Base (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tcraft.drift.surge" valueReference="150" description="wave drift surge force on the T-Craft (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="tcraft.drift.sway" valueReference="151" description="wave drift sway force on the T-Craft (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="tcraft.drift.yaw" valueReference="152" description="wave drift yaw moment on the T-Craft (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tcraft.thrust.surge" valueReference="153" description="thruster force on the T-Craft along its x axis (forward), at its centre of gravity" causality="input" variability="continuous" min="-1000000000.0" max="1000000000.0" unit="N" start="0.0"/>
    <Float64 name="tcraft.thrust.sway" valueReference="154" description="thruster force on the T-Craft along its y axis (to port), at its centre of gravity" causality="input" variability="continuous" min="-1000000000.0" max="1000000000.0" unit="N" start="0.0"/>
    <Float64 name="tcraft.thrust.yaw" valueReference="155" description="thruster moment on the T-Craft about its z axis (up; positive turns the bow to port)" causality="input" variability="continuous" min="-100000000000.0" max="100000000000.0" unit="N.m" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="92"/>
    <Output valueReference="93"/>
    <Output valueReference="94"/>
    <Output valueReference="95"/>
    <Output valueReference="96"/>
    <Output valueReference="97"/>
    <Output valueReference="98"/>
    <Output valueReference="99"/>
    <Output valueReference="100"/>
    <Output valueReference="101"/>
    <Output valueReference="102"/>
    <Output valueReference="103"/>
    <Output valueReference="104"/>
    <Output valueReference="105"/>
    <Output valueReference="106"/>
    <Output valueReference="107"/>
    <Output valueReference="108"/>
    <Output valueReference="109"/>
    <Output valueReference="110"/>
    <Output valueReference="111"/>
    <Output valueReference="112"/>
    <Output valueReference="113"/>
    <Output valueReference="114"/>
    <Output valueReference="115"/>
    <Output valueReference="116"/>
    <Output valueReference="117"/>
    <Output valueReference="118"/>
    <Output valueReference="119"/>
    <Output valueReference="120"/>
    <Output valueReference="121"/>
    <Output valueReference="122"/>
    <Output valueReference="123"/>
    <Output valueReference="124"/>
    <Output valueReference="125"/>
    <Output valueReference="126"/>
    <Output valueReference="127"/>
    <Output valueReference="128"/>
    <Output valueReference="129"/>
    <Output valueReference="130"/>
    <Output valueReference="131"/>
    <Output valueReference="132"/>
    <Output valueReference="133"/>
    <Output valueReference="134"/>
    <Output valueReference="135"/>
    <Output valueReference="136"/>
    <Output valueReference="137"/>
    <Output valueReference="140"/>
    <Output valueReference="141"/>
    <Output valueReference="142"/>
    <Output valueReference="143"/>
    <Output valueReference="144"/>
    <Output valueReference="147"/>
    <Output valueReference="148"/>
    <Output valueReference="149"/>
    <Output valueReference="150"/>
    <Output valueReference="151"/>
    <Output valueReference="152"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="114"/>
    <InitialUnknown valueReference="115"/>
    <InitialUnknown valueReference="116"/>
    <InitialUnknown valueReference="117"/>
    <InitialUnknown valueReference="118"/>
    <InitialUnknown valueReference="119"/>
    <InitialUnknown valueReference="120"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="125"/>
    <InitialUnknown valueReference="126"/>
    <InitialUnknown valueReference="127"/>
    <InitialUnknown valueReference="128"/>
    <InitialUnknown valueReference="129"/>
    <InitialUnknown valueReference="130"/>
    <InitialUnknown valueReference="131"/>
    <InitialUnknown valueReference="132"/>
    <InitialUnknown valueReference="133"/>
    <InitialUnknown valueReference="134"/>
    <InitialUnknown valueReference="135"/>
    <InitialUnknown valueReference="136"/>
    <InitialUnknown valueReference="137"/>
    <InitialUnknown valueReference="140"/>
    <InitialUnknown valueReference="141"/>
    <InitialUnknown valueReference="142"/>
    <InitialUnknown valueReference="143"/>
    <InitialUnknown valueReference="144"/>
    <InitialUnknown valueReference="147"/>
    <InitialUnknown valueReference="148"/>
    <InitialUnknown valueReference="149"/>
    <InitialUnknown valueReference="150"/>
    <InitialUnknown valueReference="151"/>
    <InitialUnknown valueReference="152"/>
  </ModelStructure>
</fmiModelDescription>
