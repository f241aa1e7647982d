<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ShipRampShip" guid="{176702cf-da33-541b-bc9e-59393a4cc501}" description="Sea Base and T-Craft (half-cylinder hulls) joined by a ramp, in regular or irregular long-crested waves" generationTool="ramp-craft fmi2-export 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ShipRampShip" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s2/m2">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="N.m.s2/rad2">
      <BaseUnit kg="1" m="2" rad="-2"/>
    </Unit>
    <Unit name="1/rad">
      <BaseUnit rad="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="File" description="a path to a file; a master resolves a relative path against the file that gives the value"><String/></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning or fmi2Discard"/>
    <Category name="logEvents" description="Model events: initialization, termination requests"/>
    <Category name="logCalls" description="Every call into the FMU"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="600.0" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="jointCase" valueReference="0" description="joints at both ramp ends: 1 = pitch, 2 = pitch-roll, 3 = pitch-roll-yaw" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="wave.model" valueReference="1" description="1 = regular, 2 = Saelid filter on white noise, 3 = JONSWAP spectrum" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="wave.seed" valueReference="2" description="seed of the random sea (models 2 and 3)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="wave.Hs" valueReference="3" description="significant wave height of the design sea; the stochastic seas scale with wave.amplitude / (Hs/2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="20.0" start="1.88"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="wave.Tp" valueReference="4" description="peak period of the spectrum (model 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1.0" max="30.0" start="8.8"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="wave.gamma" valueReference="5" description="JONSWAP peakedness (1 = Pierson-Moskowitz), model 3" causality="parameter" variability="fixed" initial="exact">
      <Real min="1.0" max="10.0" start="3.3"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="wave.components" valueReference="6" description="number of spectral components (model 3, and model 2 with wave.saelid.realisation = 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="128" start="64"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="wave.saelid.lambda" valueReference="7" description="damping of the Saelid filter (model 2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="0.999" start="0.257"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="wave.saelid.sigma" valueReference="8" description="intensity of the Saelid filter, K_w = 2 lambda w0 sigma (model 2); w0 = wave.frequency at initialization" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.6655"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="wave.noiseInterval" valueReference="9" description="the white noise is held over intervals of this length (model 2 with wave.saelid.realisation = 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="10.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="wave.saelid.realisation" valueReference="10" description="how the Saelid sea is made (model 2): 1 = wave.components components of the filter's spectrum, each loading the vessels at its own frequency (the default); 2 = the paper's filter on white noise as one component at w0 (its quadrature part drives surge, sway and yaw at low frequency, and its phase delay between the vessels is w0's at every frequency)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="tcraft.length" valueReference="11" description="length of the T-Craft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1.0" max="1000.0" start="40.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tcraft.radius" valueReference="12" description="radius of the T-Craft's half-cylinder hull" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="100.0" start="6.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="tcraft.freeboard" valueReference="13" description="deck height above the waterline (moves the joint point)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="tcraft.zetaHeave" valueReference="14" description="heave damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="tcraft.zetaRoll" valueReference="15" description="roll damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="tcraft.zetaPitch" valueReference="16" description="pitch damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="tcraft.driftTime" valueReference="17" description="surge, sway and yaw damping time: D = (M + A)/T_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="1000000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="seabase.length" valueReference="18" description="length of the Sea Base" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1.0" max="1000.0" start="200.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="seabase.radius" valueReference="19" description="radius of the Sea Base's half-cylinder hull" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="100.0" start="16.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="seabase.freeboard" valueReference="20" description="deck height above the waterline (moves the joint point)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="50.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="seabase.zetaHeave" valueReference="21" description="heave damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="seabase.zetaRoll" valueReference="22" description="roll damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="seabase.zetaPitch" valueReference="23" description="pitch damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="seabase.driftTime" valueReference="24" description="surge, sway and yaw damping time: D = (M + A)/T_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="1000000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="tcraft.viscous.zetaHeave" valueReference="25" description="hydro.model = 2: linear viscous heave damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="tcraft.viscous.zetaPitch" valueReference="26" description="hydro.model = 2: linear viscous pitch damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="tcraft.viscous.quadratic.surge" valueReference="27" description="quadratic surge damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="tcraft.viscous.quadratic.sway" valueReference="28" description="quadratic sway damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="tcraft.viscous.quadratic.heave" valueReference="29" description="quadratic heave damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="tcraft.viscous.quadratic.roll" valueReference="30" description="quadratic roll damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="tcraft.viscous.quadratic.pitch" valueReference="31" description="quadratic pitch damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="tcraft.viscous.quadratic.yaw" valueReference="32" description="quadratic yaw damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="seabase.viscous.zetaHeave" valueReference="33" description="hydro.model = 2: linear viscous heave damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="seabase.viscous.zetaPitch" valueReference="34" description="hydro.model = 2: linear viscous pitch damping ratio on top of the database's radiation (0 = radiation alone)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="seabase.viscous.quadratic.surge" valueReference="35" description="quadratic surge damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="seabase.viscous.quadratic.sway" valueReference="36" description="quadratic sway damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="seabase.viscous.quadratic.heave" valueReference="37" description="quadratic heave damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/m2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="seabase.viscous.quadratic.roll" valueReference="38" description="quadratic roll damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="seabase.viscous.quadratic.pitch" valueReference="39" description="quadratic pitch damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="seabase.viscous.quadratic.yaw" valueReference="40" description="quadratic yaw damping: -q |v| v on the body-axis velocity (either hydro.model; 0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="seabase.yawPeriod" valueReference="41" description="period of the Sea Base's weak yaw spring" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1.0" max="1000000.0" start="300.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="water.density" valueReference="42" description="sea water density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="500.0" max="2000.0" start="1025.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="ramp.width" valueReference="43" description="ramp width" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.1" max="100.0" start="6.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="ramp.massPerLength" valueReference="44" description="ramp mass per metre of length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m" min="1.0" max="1000000.0" start="2000.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="ramp.thickness" valueReference="45" description="ramp thickness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="10.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="ramp.initialLength" valueReference="46" description="ramp length at the start" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.0" max="30.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="ramp.minLength" valueReference="47" description="shortest ramp" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.5" max="100.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="ramp.maxLength" valueReference="48" description="longest ramp" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.5" max="100.0" start="30.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="ramp.timeConstant" valueReference="49" description="time constant of the ramp-length actuator" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="10000.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="ramp.maxRate" valueReference="50" description="fastest ramp extension" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1e-6" max="100.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="heading.initial" valueReference="51" description="wave heading at the start (default 45 deg): 0 = waves from the T-Craft toward the Sea Base, toward both bows (following seas), pi/2 = beam seas; the heading then follows cmd.heading through its actuator, so for a fixed heading give both the same value" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-3.2" max="3.2" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="heading.timeConstant" valueReference="52" description="time constant of turning the pair in the waves" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100000.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="heading.maxRate" valueReference="53" description="fastest turn" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="1e-6" max="10.0" start="0.008726646259971648"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="solver.maxStep" valueReference="54" description="largest internal RK4 step (shortened automatically for stiff joint springs)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="1.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="solver.maxAngle" valueReference="55" description="a vessel roll or pitch beyond this is reported as divergence" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.05" max="1.5" start="1.0471975511965976"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="solver.waveLoads" valueReference="56" description="loads of a spectral sea: 1 = every component at every right-hand side, 2 = expanded once per internal step about each hull's pose (within 1e-6 of 1; the default)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="solver.splitRoll" valueReference="57" description="where the joints' roll springs would shorten the internal step, apply them as half-step kicks around each RK4 step instead (the impulse method; the ramp's roll about its own axis)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="hydro.damping" valueReference="58" description="linear hydrodynamic damping on (off only for energy checks; with hydro.model = 2, the viscous roll and drift damping)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="hydro.model" valueReference="59" description="hydrodynamics: 1 = the paper's (constant added mass, damping ratios, Froude-Krylov loads); 2 = seakeeping from a boundary-element database (A-infinity, radiation memory, Froude-Krylov plus diffraction)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="hydro.seabase.database" valueReference="60" description="hydro.model = 2: the Sea Base's database file (python -m rampcraft hydrodb); empty = resources/sea-base.json of this FMU" causality="parameter" variability="fixed" initial="exact">
      <String declaredType="File" start=""/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="hydro.tcraft.database" valueReference="61" description="hydro.model = 2: the T-Craft's database file; empty = resources/t-craft.json of this FMU" causality="parameter" variability="fixed" initial="exact">
      <String declaredType="File" start=""/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="ramp.detached" valueReference="62" description="float each vessel alone, without the ramp and its weight (for response amplitude operators and free decay)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="tcraft.stationKeeping" valueReference="63" description="hold the T-Craft on station in surge, sway and yaw with spring-dampers (a dynamic-positioning loop); off = the paper's free T-Craft held only by the ramp" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="tcraft.stationKeeping.surge.period" valueReference="64" description="undamped natural period of the T-Craft's station keeping in surge (on its mass with added mass)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="tcraft.stationKeeping.surge.dampingRatio" valueReference="65" description="damping ratio of the T-Craft's station keeping in surge" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="tcraft.stationKeeping.sway.period" valueReference="66" description="undamped natural period of the T-Craft's station keeping in sway (on its mass with added mass)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="tcraft.stationKeeping.sway.dampingRatio" valueReference="67" description="damping ratio of the T-Craft's station keeping in sway" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="tcraft.stationKeeping.yaw.period" valueReference="68" description="undamped natural period of the T-Craft's station keeping in yaw (on its mass with added mass)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1.0" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="tcraft.stationKeeping.yaw.dampingRatio" valueReference="69" description="damping ratio of the T-Craft's station keeping in yaw" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="wave.amplitude" valueReference="70" description="regular-wave amplitude; for models 2 and 3 the sea's Hs/2 (scales the design sea)" causality="input" variability="continuous">
      <Real unit="m" min="0.0" max="20.0" start="0.94"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="wave.frequency" valueReference="71" description="regular-wave frequency; for model 2 the modal frequency (read at initialization)" causality="input" variability="continuous">
      <Real unit="rad/s" min="0.05" max="10.0" start="0.714"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="cmd.rampLength" valueReference="72" description="commanded ramp length (held within ramp.minLength..maxLength)" causality="input" variability="continuous">
      <Real unit="m" min="0.5" max="100.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="cmd.heading" valueReference="73" description="commanded wave heading (as heading.initial: 0 = waves from the T-Craft toward the Sea Base, following seas; pi/2 = beam seas); the heading moves from heading.initial toward it through its actuator (heading.timeConstant), so set heading.initial too for a heading from the start" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.2" max="3.2" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="joint.tc.pitch.k" valueReference="74" description="pitch spring of the tc joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous">
      <Real unit="N.m/rad" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="joint.tc.pitch.c" valueReference="75" description="pitch damper of the tc joint" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="joint.tc.roll.k" valueReference="76" description="roll spring of the tc joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous">
      <Real unit="N.m/rad" min="0.0" max="1000000000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="joint.tc.roll.c" valueReference="77" description="roll damper of the tc joint" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="joint.tc.yaw.k" valueReference="78" description="yaw spring of the tc joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous">
      <Real unit="N.m/rad" min="0.0" max="1000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="joint.tc.yaw.c" valueReference="79" description="yaw damper of the tc joint" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="joint.sb.pitch.k" valueReference="80" description="pitch spring of the sb joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous">
      <Real unit="N.m/rad" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="joint.sb.pitch.c" valueReference="81" description="pitch damper of the sb joint" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="joint.sb.roll.k" valueReference="82" description="roll spring of the sb joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous">
      <Real unit="N.m/rad" min="0.0" max="1000000000000.0" start="100000.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="joint.sb.roll.c" valueReference="83" description="roll damper of the sb joint" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="joint.sb.yaw.k" valueReference="84" description="yaw spring of the sb joint (ignored where the joint case locks the axis; roll and yaw start at the paper's minimum springs, which keep the ramp upright)" causality="input" variability="continuous">
      <Real unit="N.m/rad" min="0.0" max="1000000000000.0" start="1000000.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="joint.sb.yaw.c" valueReference="85" description="yaw damper of the sb joint" causality="input" variability="continuous">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="fin.torque" valueReference="86" description="commanded fin torque about the T-Craft's y axis (positive lowers its bow); the fins make it as far as their lift allows (fin.appliedTorque)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="fin.flowSpeed" valueReference="87" description="flow speed past the fins (forward speed or current); 0 = no flow, no lift" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="50.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="fin.area" valueReference="88" description="fin area (all fins)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.0" max="10000.0" start="58.25"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="fin.lever" valueReference="89" description="lever arm of the fin force about the T-Craft's centre" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="fin.liftSlope" valueReference="90" description="fin lift slope dC_L/dalpha (2 pi: thin aerofoil)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" min="0.0" max="20.0" start="6.283185307179586"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="fin.stallAngle" valueReference="91" description="fin angle of the most lift" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5" start="0.2617993877991494"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="fin.appliedTorque" valueReference="92" description="fin torque the fins make: the command, or the torque at stall (0 without flow)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="fin.angle" valueReference="93" description="fin angle the applied torque needs" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="ramp.roll" valueReference="94" description="ramp roll in the world (ZYX Euler)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="ramp.pitch" valueReference="95" description="ramp pitch in the world (ZYX Euler), positive lowers the Sea Base end" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="ramp.yaw" valueReference="96" description="ramp yaw in the world (ZYX Euler)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="joint.tc.pitch" valueReference="97" description="pitch of the ramp relative to the tc vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="joint.tc.roll" valueReference="98" description="roll of the ramp relative to the tc vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="joint.tc.yaw" valueReference="99" description="yaw of the ramp relative to the tc vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="joint.sb.pitch" valueReference="100" description="pitch of the ramp relative to the sb vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="joint.sb.roll" valueReference="101" description="roll of the ramp relative to the sb vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="joint.sb.yaw" valueReference="102" description="yaw of the ramp relative to the sb vessel (a locked axis reads its residual)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="joint.tc.pitch.torque" valueReference="103" description="spring-damper torque on the tc pitch axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="joint.tc.roll.torque" valueReference="104" description="spring-damper torque on the tc roll axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="joint.tc.yaw.torque" valueReference="105" description="spring-damper torque on the tc yaw axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="joint.sb.pitch.torque" valueReference="106" description="spring-damper torque on the sb pitch axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="joint.sb.roll.torque" valueReference="107" description="spring-damper torque on the sb roll axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="joint.sb.yaw.torque" valueReference="108" description="spring-damper torque on the sb yaw axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="tcraft.heave" valueReference="109" description="heave of the centre of gravity about its unloaded rest, up" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="tcraft.z" valueReference="110" description="absolute height of the centre of gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="tcraft.roll" valueReference="111" description="roll (ZYX Euler), positive lowers starboard" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="tcraft.pitch" valueReference="112" description="pitch (ZYX Euler), positive lowers the bow" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="tcraft.yaw" valueReference="113" description="yaw (ZYX Euler), positive turns the bow to port" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="tcraft.heaveRate" valueReference="114" description="vertical velocity of the centre of gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="tcraft.rollRate" valueReference="115" description="roll rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="tcraft.pitchRate" valueReference="116" description="pitch rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="seabase.heave" valueReference="117" description="heave of the centre of gravity about its unloaded rest, up" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="seabase.z" valueReference="118" description="absolute height of the centre of gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="seabase.roll" valueReference="119" description="roll (ZYX Euler), positive lowers starboard" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="seabase.pitch" valueReference="120" description="pitch (ZYX Euler), positive lowers the bow" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="seabase.yaw" valueReference="121" description="yaw (ZYX Euler), positive turns the bow to port" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="seabase.heaveRate" valueReference="122" description="vertical velocity of the centre of gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="seabase.rollRate" valueReference="123" description="roll rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="seabase.pitchRate" valueReference="124" description="pitch rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="tcraft.surge" valueReference="125" description="T-Craft surge about its rest position" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="tcraft.sway" valueReference="126" description="T-Craft sway" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="deltaHeave" valueReference="127" description="tcraft.z - seabase.z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="attach.tc.z" valueReference="128" description="height of the T-Craft joint point" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="attach.sb.z" valueReference="129" description="height of the Sea Base joint point" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="attach.dz" valueReference="130" description="attach.tc.z - attach.sb.z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="attach.dzRate" valueReference="131" description="rate of attach.dz" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="ramp.length" valueReference="132" description="actual ramp length after its actuator" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="heading" valueReference="133" description="actual wave heading after its actuator" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="wave.elevation.tc" valueReference="134" description="wave elevation at the T-Craft's centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="wave.elevation.sb" valueReference="135" description="wave elevation at the Sea Base's centre" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="energy" valueReference="136" description="mechanical energy: kinetic with added mass, hydrostatic, springs, ramp gravity" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="constraintError" valueReference="137" description="largest joint constraint residual" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="joint.rollAxis" valueReference="138" description="pitch-roll joints (jointCase = 2): 1 = pitch pin in the vessel, the roll axis the ramp's own x axis, tilting with the hinge pitch; 2 = the cross turned, roll pin in the vessel (its x axis, level) and pitch pin in the ramp (a diagnostic)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="hydro.wavePose" valueReference="139" description="where each hull's wave loads are evaluated: 1 = its current position and yaw; 2 = its rest position and yaw 0, as the linear model has them; 3 = its rest position with its current yaw (2 and 3 are diagnostics: they remove the loads' dependence on the motion)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="attach.tc.zRate" valueReference="140" description="vertical velocity of the T-Craft joint point (absolute)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="attach.sb.zRate" valueReference="141" description="vertical velocity of the Sea Base joint point (absolute)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="attach.tc.zAcc" valueReference="142" description="vertical acceleration of the T-Craft joint point (absolute)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="attach.sb.zAcc" valueReference="143" description="vertical acceleration of the Sea Base joint point (absolute)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="attach.dzAcc" valueReference="144" description="rate of attach.dzRate: attach.tc.zAcc - attach.sb.zAcc" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="wave.spreading" valueReference="145" description="directional spreading s of the spectral seas (model 3, and model 2 with wave.saelid.realisation = 1): each component travels at its own direction off the heading, D(theta) ~ cos^2s(theta/2); 0 = long-crested (the default), 2 a wide sea, 10 a narrow one" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="hydro.secondOrder" valueReference="146" description="second-order wave loads with hydro.model = 2: 0 = those the nonlinear terms make (loads at the hulls' current pose, in their body axes, and the added mass's Munk terms; no drift); 1 = mean and slow wave drift from potential flow (the databases' drift forms on the coupled linear motions, Newman's approximation) with the first-order loads at the rest pose; 2 = as 1 without the drift (a diagnostic)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="seabase.drift.surge" valueReference="147" description="wave drift surge force on the Sea Base (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="seabase.drift.sway" valueReference="148" description="wave drift sway force on the Sea Base (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="seabase.drift.yaw" valueReference="149" description="wave drift yaw moment on the Sea Base (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="tcraft.drift.surge" valueReference="150" description="wave drift surge force on the T-Craft (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="tcraft.drift.sway" valueReference="151" description="wave drift sway force on the T-Craft (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="tcraft.drift.yaw" valueReference="152" description="wave drift yaw moment on the T-Craft (mean and slow, body axes; 0 unless hydro.secondOrder = 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="tcraft.thrust.surge" valueReference="153" description="thruster force on the T-Craft along its x axis (forward), at its centre of gravity" causality="input" variability="continuous">
      <Real unit="N" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="tcraft.thrust.sway" valueReference="154" description="thruster force on the T-Craft along its y axis (to port), at its centre of gravity" causality="input" variability="continuous">
      <Real unit="N" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="tcraft.thrust.yaw" valueReference="155" description="thruster moment on the T-Craft about its z axis (up; positive turns the bow to port)" causality="input" variability="continuous">
      <Real unit="N.m" min="-100000000000.0" max="100000000000.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
