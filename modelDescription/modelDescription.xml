<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MultiContactCoM" guid="{8b541da0-7fb5-ff90-4cd0-a36fa912fd2b}" description="Online multi-contact 3D CoM trajectory generator (Morisawa et al.): CoM, ZMP and limb wrench references from a contact plan and measured contact wrenches." version="0.1.0" generationTool="fmu-build (multicontact-com 0.1.0)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MultiContactCoM" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="us">
      <BaseUnit s="1" factor="1e-6"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors (always passed to the logger)."/>
    <Category name="logStatusWarning" description="Warnings."/>
    <Category name="logEvents" description="Initialization, phase changes, replanning, resets."/>
    <Category name="logAll" description="Everything, including a trace of every FMI call."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="28.85" stepSize="0.005"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="mass" valueReference="1" description="Total robot mass m, 1 to 1000 kg (fixed)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1.0" max="1000.0" start="65.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="gravity" valueReference="2" description="Gravity g, 1 to 30 m/s2 (fixed)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="1.0" max="30.0" start="9.8"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="dt" valueReference="3" description="Control period DeltaT of the internal control cycles, in (0, 0.1] s (fixed); cycles run on the grid startTime + k*dt." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" max="0.1" start="0.005"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="previewTime" valueReference="4" description="Preview time T_p = F*dt of the long-term window (fixed): an integer multiple of dt, 2 to 100000 periods." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="1.6"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="shortTermPoles[1]" valueReference="5" description="Closed-loop eigenvalue 1 of the short-term tracking (eq. 26), in [0, 1); the two larger ones in [exp(-dt/0.05 s), exp(-dt/2 s)], a tracking time constant of 50 ms to 2 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real start="0.015"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="shortTermPoles[2]" valueReference="6" description="Closed-loop eigenvalue 2 of the short-term tracking (eq. 26), in [0, 1); the two larger ones in [exp(-dt/0.05 s), exp(-dt/2 s)], a tracking time constant of 50 ms to 2 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real start="0.985"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="shortTermPoles[3]" valueReference="7" description="Closed-loop eigenvalue 3 of the short-term tracking (eq. 26), in [0, 1); the two larger ones in [exp(-dt/0.05 s), exp(-dt/2 s)], a tracking time constant of 50 ms to 2 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real start="0.985"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="sigma.x" valueReference="8" description="Constant moment term sigma_x of eq. 14-16 (sigma = -dL/dt + internal-force and contact moments, eq. 15), |sigma| &lt;= 0.5 m * mass * gravity; it shifts the representative point u of eq. 17; the limb wrenches keep dL/dt = 0 (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="sigma.y" valueReference="9" description="Constant moment term sigma_y of eq. 14-16 (sigma = -dL/dt + internal-force and contact moments, eq. 15), |sigma| &lt;= 0.5 m * mass * gravity; it shifts the representative point u of eq. 17; the limb wrenches keep dL/dt = 0 (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="minPendulumHeight" valueReference="10" description="Smallest accepted virtual pendulum height z_G - sum(alpha p_z) of eq. 18, 0.01 to 1 m (fixed)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="1.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="contactThreshold" valueReference="11" description="Normal force above which a limb counts as in contact, &gt; 0 and at most mass * gravity (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="N" start="7.9625"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="contactDebounce" valueReference="12" description="Consecutive control cycles above contactThreshold that confirm a contact, 0 to 1000; a landing is taken at the first of them (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Integer min="0" max="1000" start="2"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="timingMargin" valueReference="13" description="Largest shortening or extension of a phase by the contact-timing adjustment, 0 to 2 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="0.0" max="2.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="landingSpeed" valueReference="14" description="Speed of the swing limb along the surface normal during the acceptable landing time, 0.01 to 2 m/s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m/s" min="0.01" max="2.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="friction" valueReference="15" description="Friction coefficient mu of the friction pyramids, 0.05 to 2; contact slopes up to atan(mu) are accepted (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real min="0.05" max="2.0" start="0.7"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="contactSensing" valueReference="16" description="true: detect contacts from the measured wrench inputs; false: ignore them and assume every contact happens as planned (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="measuredPositionsConnected" valueReference="18" description="true: the &lt;limb&gt;.measured.position inputs carry the plant&apos;s limb positions, and a landed contact and the CoM-height correction use the measured position at the onset of the contact; false: the limb&apos;s reference position (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="plan" valueReference="17" description="Contact plan: the TOML text itself when the value contains a line break, else a path or file: URI of a plan file (a regular file of at most 16 MiB); empty = resources/default_plan.toml. Setting it between steps replans online; on error the old plan keeps running (tunable)." causality="parameter" variability="tunable" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="leftFoot.measured.force.x" valueReference="100" description="Measured contact force of the left foot (world frame), x; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="leftFoot.measured.force.y" valueReference="101" description="Measured contact force of the left foot (world frame), y; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="leftFoot.measured.force.z" valueReference="102" description="Measured contact force of the left foot (world frame), z; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="leftFoot.measured.moment.x" valueReference="103" description="Measured contact moment of the left foot about its contact position (world frame), x; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="leftFoot.measured.moment.y" valueReference="104" description="Measured contact moment of the left foot about its contact position (world frame), y; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="leftFoot.measured.moment.z" valueReference="105" description="Measured contact moment of the left foot about its contact position (world frame), z; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="rightFoot.measured.force.x" valueReference="106" description="Measured contact force of the right foot (world frame), x; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="rightFoot.measured.force.y" valueReference="107" description="Measured contact force of the right foot (world frame), y; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="rightFoot.measured.force.z" valueReference="108" description="Measured contact force of the right foot (world frame), z; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="rightFoot.measured.moment.x" valueReference="109" description="Measured contact moment of the right foot about its contact position (world frame), x; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="rightFoot.measured.moment.y" valueReference="110" description="Measured contact moment of the right foot about its contact position (world frame), y; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="rightFoot.measured.moment.z" valueReference="111" description="Measured contact moment of the right foot about its contact position (world frame), z; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="leftHand.measured.force.x" valueReference="112" description="Measured contact force of the left hand (world frame), x; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="leftHand.measured.force.y" valueReference="113" description="Measured contact force of the left hand (world frame), y; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="leftHand.measured.force.z" valueReference="114" description="Measured contact force of the left hand (world frame), z; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="leftHand.measured.moment.x" valueReference="115" description="Measured contact moment of the left hand about its contact position (world frame), x; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="leftHand.measured.moment.y" valueReference="116" description="Measured contact moment of the left hand about its contact position (world frame), y; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="leftHand.measured.moment.z" valueReference="117" description="Measured contact moment of the left hand about its contact position (world frame), z; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="rightHand.measured.force.x" valueReference="118" description="Measured contact force of the right hand (world frame), x; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="rightHand.measured.force.y" valueReference="119" description="Measured contact force of the right hand (world frame), y; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="rightHand.measured.force.z" valueReference="120" description="Measured contact force of the right hand (world frame), z; any finite value (a normal force at most contactThreshold, pulling included, is no contact)." causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="rightHand.measured.moment.x" valueReference="121" description="Measured contact moment of the right hand about its contact position (world frame), x; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="rightHand.measured.moment.y" valueReference="122" description="Measured contact moment of the right hand about its contact position (world frame), y; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="rightHand.measured.moment.z" valueReference="123" description="Measured contact moment of the right hand about its contact position (world frame), z; any finite value." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="modification.nextLandingOffset.x" valueReference="124" description="Offset added to the position of the next landing, x (absolute offset from the loaded plan; clamped to a horizontal norm of 0.5 m and |z| &lt;= 0.3 m)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="modification.nextLandingOffset.y" valueReference="125" description="Offset added to the position of the next landing, y (absolute offset from the loaded plan; clamped to a horizontal norm of 0.5 m and |z| &lt;= 0.3 m)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="modification.nextLandingOffset.z" valueReference="126" description="Offset added to the position of the next landing, z (absolute offset from the loaded plan; clamped to a horizontal norm of 0.5 m and |z| &lt;= 0.3 m)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="modification.currentDurationChange" valueReference="127" description="Change of the current phase&apos;s duration, any finite value (the duration is clamped to the phase&apos;s min/max)." causality="input" variability="continuous">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="modification.nextDurationChange" valueReference="128" description="Change of the next phase&apos;s duration, any finite value (the duration is clamped to the phase&apos;s min/max)." causality="input" variability="continuous">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="modification.comHeightOffset" valueReference="129" description="Offset added to every CoM height waypoint from now on, at most +0.5 m and down to the offset that makes the plan&apos;s lowest virtual pendulum minPendulumHeight tall (refused outside)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="leftFoot.measured.position.x" valueReference="130" description="Measured position of the left foot (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), x; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="leftFoot.measured.position.y" valueReference="131" description="Measured position of the left foot (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), y; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="leftFoot.measured.position.z" valueReference="132" description="Measured position of the left foot (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), z; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="rightFoot.measured.position.x" valueReference="133" description="Measured position of the right foot (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), x; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="rightFoot.measured.position.y" valueReference="134" description="Measured position of the right foot (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), y; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="rightFoot.measured.position.z" valueReference="135" description="Measured position of the right foot (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), z; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="leftHand.measured.position.x" valueReference="136" description="Measured position of the left hand (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), x; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="leftHand.measured.position.y" valueReference="137" description="Measured position of the left hand (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), y; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="leftHand.measured.position.z" valueReference="138" description="Measured position of the left hand (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), z; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="rightHand.measured.position.x" valueReference="139" description="Measured position of the right hand (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), x; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="rightHand.measured.position.y" valueReference="140" description="Measured position of the right hand (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), y; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="rightHand.measured.position.z" valueReference="141" description="Measured position of the right hand (world frame, the plant&apos;s forward kinematics; the point its measured wrench is about), z; any finite value, used when measuredPositionsConnected (a landing correction is clamped to 0.2 m along the contact normal)." causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="com.x" valueReference="200" description="CoM position, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="com.y" valueReference="201" description="CoM position, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="com.z" valueReference="202" description="CoM position, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="comVel.x" valueReference="203" description="CoM velocity, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="comVel.y" valueReference="204" description="CoM velocity, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="comVel.z" valueReference="205" description="CoM velocity, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="comAcc.x" valueReference="206" description="CoM acceleration, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="comAcc.y" valueReference="207" description="CoM acceleration, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="comAcc.z" valueReference="208" description="CoM acceleration, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="zmp.x" valueReference="209" description="Generated ZMP of the short-term trajectory (held over the next control cycle), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="zmp.y" valueReference="210" description="Generated ZMP of the short-term trajectory (held over the next control cycle), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="zmp.z" valueReference="211" description="Generated ZMP of the short-term trajectory (held over the next control cycle), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="feasibleZmp.x" valueReference="230" description="Feasible ZMP realisable by the current contacts (QP force distribution; equals zmp when no QP was needed), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="feasibleZmp.y" valueReference="231" description="Feasible ZMP realisable by the current contacts (QP force distribution; equals zmp when no QP was needed), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="feasibleZmp.z" valueReference="232" description="Feasible ZMP realisable by the current contacts (QP force distribution; equals zmp when no QP was needed), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="plannedZmp.x" valueReference="212" description="Planned ZMP (representative point of the plan), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="plannedZmp.y" valueReference="213" description="Planned ZMP (representative point of the plan), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="plannedZmp.z" valueReference="214" description="Planned ZMP (representative point of the plan), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="omega.x" valueReference="215" description="Natural frequency omega of the virtual pendulum (eq. 18), x axis." causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="omega.y" valueReference="216" description="Natural frequency omega of the virtual pendulum (eq. 18), y axis." causality="output" variability="continuous" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="phase" valueReference="220" description="Current phase index (0-based)." causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="phaseStart" valueReference="227" description="When the current phase began, after the contact-timing adjustment: a landing is taken at the first sample of its (debounced) contact, so the phase index changes contactDebounce - 1 cycles after this time." causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="phaseTimeLeft" valueReference="221" description="Time left in the current phase (nominal end after adjustments)." causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="timingShift" valueReference="222" description="Accumulated timing shift of the plan by the contact-timing adjustment (negative: ahead)." causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="missedContacts" valueReference="223" description="Phases that ended at their maximum duration without the expected contact." causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="qpStatus" valueReference="224" description="Feasible-ZMP force distribution this cycle: 0 = not needed, 1 = solved, &gt;= 2 = failure (previous solution kept)." causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="qpFallbacks" valueReference="228" description="QPs of the feasible-ZMP force distribution solved by the clarabel fallback since initialization (the warm-started active-set method did not converge or met a singular working set)." causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="computeTime" valueReference="225" description="Wall-clock time spent in the control cycles of the last fmi2DoStep. Non-deterministic (with computeTimeMax the only such outputs): excluded from reproducibility guarantees and from FMU states." causality="output" variability="continuous" initial="calculated">
      <Real unit="us"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="computeTimeMax" valueReference="226" description="Largest computeTime of one fmi2DoStep since instantiation or fmi2Reset (the worst case seen). Non-deterministic; not part of FMU states." causality="output" variability="continuous" initial="calculated">
      <Real unit="us"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="leftFoot.position.x" valueReference="300" description="Reference position of the left foot (contact position in contact, else swing trajectory), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="leftFoot.position.y" valueReference="301" description="Reference position of the left foot (contact position in contact, else swing trajectory), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="leftFoot.position.z" valueReference="302" description="Reference position of the left foot (contact position in contact, else swing trajectory), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="leftFoot.velocity.x" valueReference="303" description="Reference velocity of the left foot, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="leftFoot.velocity.y" valueReference="304" description="Reference velocity of the left foot, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="leftFoot.velocity.z" valueReference="305" description="Reference velocity of the left foot, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="leftFoot.inContact" valueReference="306" description="The left foot is in contact according to the (timing-adjusted) plan." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="leftFoot.contactDetected" valueReference="307" description="Contact of the left foot detected from the measured wrench (equals inContact without sensing)." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="leftFoot.ratio.x" valueReference="308" description="Force distribution ratio alpha of the left foot (eq. 12), x." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="leftFoot.ratio.y" valueReference="309" description="Force distribution ratio alpha of the left foot (eq. 12), y." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="leftFoot.ratio.z" valueReference="310" description="Force distribution ratio alpha of the left foot (eq. 12), z." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="leftFoot.force.x" valueReference="311" description="Reference force of the left foot (eq. 10-12, world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="leftFoot.force.y" valueReference="312" description="Reference force of the left foot (eq. 10-12, world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="leftFoot.force.z" valueReference="313" description="Reference force of the left foot (eq. 10-12, world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="leftFoot.moment.x" valueReference="314" description="Reference moment of the left foot about its position (world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="leftFoot.moment.y" valueReference="315" description="Reference moment of the left foot about its position (world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="leftFoot.moment.z" valueReference="316" description="Reference moment of the left foot about its position (world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="rightFoot.position.x" valueReference="350" description="Reference position of the right foot (contact position in contact, else swing trajectory), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="rightFoot.position.y" valueReference="351" description="Reference position of the right foot (contact position in contact, else swing trajectory), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="rightFoot.position.z" valueReference="352" description="Reference position of the right foot (contact position in contact, else swing trajectory), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="rightFoot.velocity.x" valueReference="353" description="Reference velocity of the right foot, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="rightFoot.velocity.y" valueReference="354" description="Reference velocity of the right foot, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="rightFoot.velocity.z" valueReference="355" description="Reference velocity of the right foot, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="rightFoot.inContact" valueReference="356" description="The right foot is in contact according to the (timing-adjusted) plan." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="rightFoot.contactDetected" valueReference="357" description="Contact of the right foot detected from the measured wrench (equals inContact without sensing)." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="rightFoot.ratio.x" valueReference="358" description="Force distribution ratio alpha of the right foot (eq. 12), x." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="rightFoot.ratio.y" valueReference="359" description="Force distribution ratio alpha of the right foot (eq. 12), y." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="rightFoot.ratio.z" valueReference="360" description="Force distribution ratio alpha of the right foot (eq. 12), z." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="rightFoot.force.x" valueReference="361" description="Reference force of the right foot (eq. 10-12, world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="rightFoot.force.y" valueReference="362" description="Reference force of the right foot (eq. 10-12, world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="rightFoot.force.z" valueReference="363" description="Reference force of the right foot (eq. 10-12, world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="rightFoot.moment.x" valueReference="364" description="Reference moment of the right foot about its position (world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="rightFoot.moment.y" valueReference="365" description="Reference moment of the right foot about its position (world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="rightFoot.moment.z" valueReference="366" description="Reference moment of the right foot about its position (world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="leftHand.position.x" valueReference="400" description="Reference position of the left hand (contact position in contact, else swing trajectory), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="leftHand.position.y" valueReference="401" description="Reference position of the left hand (contact position in contact, else swing trajectory), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="leftHand.position.z" valueReference="402" description="Reference position of the left hand (contact position in contact, else swing trajectory), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="leftHand.velocity.x" valueReference="403" description="Reference velocity of the left hand, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="leftHand.velocity.y" valueReference="404" description="Reference velocity of the left hand, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="leftHand.velocity.z" valueReference="405" description="Reference velocity of the left hand, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="leftHand.inContact" valueReference="406" description="The left hand is in contact according to the (timing-adjusted) plan." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="leftHand.contactDetected" valueReference="407" description="Contact of the left hand detected from the measured wrench (equals inContact without sensing)." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="leftHand.ratio.x" valueReference="408" description="Force distribution ratio alpha of the left hand (eq. 12), x." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="leftHand.ratio.y" valueReference="409" description="Force distribution ratio alpha of the left hand (eq. 12), y." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="leftHand.ratio.z" valueReference="410" description="Force distribution ratio alpha of the left hand (eq. 12), z." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="leftHand.force.x" valueReference="411" description="Reference force of the left hand (eq. 10-12, world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="leftHand.force.y" valueReference="412" description="Reference force of the left hand (eq. 10-12, world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="leftHand.force.z" valueReference="413" description="Reference force of the left hand (eq. 10-12, world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="leftHand.moment.x" valueReference="414" description="Reference moment of the left hand about its position (world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="leftHand.moment.y" valueReference="415" description="Reference moment of the left hand about its position (world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="leftHand.moment.z" valueReference="416" description="Reference moment of the left hand about its position (world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="rightHand.position.x" valueReference="450" description="Reference position of the right hand (contact position in contact, else swing trajectory), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="rightHand.position.y" valueReference="451" description="Reference position of the right hand (contact position in contact, else swing trajectory), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="rightHand.position.z" valueReference="452" description="Reference position of the right hand (contact position in contact, else swing trajectory), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="rightHand.velocity.x" valueReference="453" description="Reference velocity of the right hand, x." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="rightHand.velocity.y" valueReference="454" description="Reference velocity of the right hand, y." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="rightHand.velocity.z" valueReference="455" description="Reference velocity of the right hand, z." causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="rightHand.inContact" valueReference="456" description="The right hand is in contact according to the (timing-adjusted) plan." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="rightHand.contactDetected" valueReference="457" description="Contact of the right hand detected from the measured wrench (equals inContact without sensing)." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="rightHand.ratio.x" valueReference="458" description="Force distribution ratio alpha of the right hand (eq. 12), x." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 150 -->
    <ScalarVariable name="rightHand.ratio.y" valueReference="459" description="Force distribution ratio alpha of the right hand (eq. 12), y." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 151 -->
    <ScalarVariable name="rightHand.ratio.z" valueReference="460" description="Force distribution ratio alpha of the right hand (eq. 12), z." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 152 -->
    <ScalarVariable name="rightHand.force.x" valueReference="461" description="Reference force of the right hand (eq. 10-12, world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 153 -->
    <ScalarVariable name="rightHand.force.y" valueReference="462" description="Reference force of the right hand (eq. 10-12, world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 154 -->
    <ScalarVariable name="rightHand.force.z" valueReference="463" description="Reference force of the right hand (eq. 10-12, world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 155 -->
    <ScalarVariable name="rightHand.moment.x" valueReference="464" description="Reference moment of the right hand about its position (world frame), x." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 156 -->
    <ScalarVariable name="rightHand.moment.y" valueReference="465" description="Reference moment of the right hand about its position (world frame), y." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 157 -->
    <ScalarVariable name="rightHand.moment.z" valueReference="466" description="Reference moment of the right hand about its position (world frame), z." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 158 -->
    <ScalarVariable name="command.gait" valueReference="40" description="Gait of the footsteps generated from velocity commands: 0 biped, 1 quadruped trot (diagonal pairs foot + opposite hand, two-limb support 0.6/0.4, four-limb support 0.3/0.2) with the plan&apos;s hand contacts; a change applies from the next step boundary (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 159 -->
    <ScalarVariable name="gait.singleSupport" valueReference="41" description="Nominal single-support duration of a generated biped step, 0.2 to 3 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="0.9"/>
    </ScalarVariable>
    <!-- index 160 -->
    <ScalarVariable name="gait.doubleSupport" valueReference="42" description="Nominal double-support duration of a generated biped step, 0.05 to 3 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="0.35"/>
    </ScalarVariable>
    <!-- index 161 -->
    <ScalarVariable name="gait.trotTwoLimbSupport" valueReference="43" description="Nominal two-limb support duration of a generated trot step, 0.2 to 3 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="0.9"/>
    </ScalarVariable>
    <!-- index 162 -->
    <ScalarVariable name="gait.trotFourLimbSupport" valueReference="44" description="Nominal four-limb support duration of a generated trot step, 0.05 to 3 s (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" start="0.25"/>
    </ScalarVariable>
    <!-- index 163 -->
    <ScalarVariable name="step.width" valueReference="45" description="Nominal step width: lateral distance of the feet&apos;s centres in a generated stance, 0.05 to 1 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 164 -->
    <ScalarVariable name="step.maxForward" valueReference="46" description="Largest forward displacement of the base per generated step, 0 to 1 m; command.velocity.x is clamped to it over the step duration (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.3"/>
    </ScalarVariable>
    <!-- index 165 -->
    <ScalarVariable name="step.maxBackward" valueReference="47" description="Largest backward displacement of the base per generated step, 0 to 1 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 166 -->
    <ScalarVariable name="step.maxSideways" valueReference="48" description="Largest sideways displacement of the base per generated step, 0 to 0.5 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.15"/>
    </ScalarVariable>
    <!-- index 167 -->
    <ScalarVariable name="step.maxTurn" valueReference="49" description="Largest turn of the base per generated step, 0 to 1.5 rad; command.yawRate is clamped to it over the step duration (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" start="0.4"/>
    </ScalarVariable>
    <!-- index 168 -->
    <ScalarVariable name="step.minSeparation" valueReference="50" description="Smallest lateral distance of a landing foot&apos;s centre from the standing foot&apos;s, in the standing foot&apos;s frame, 0 to 1 m (above step.width it widens every stance; the soles are kept disjoint too) (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.16"/>
    </ScalarVariable>
    <!-- index 169 -->
    <ScalarVariable name="idleLimbsFollowBase" valueReference="51" description="true: in plan mode too, a limb without a pending landing follows its idlePose relative to the base (always so while walking by command); false: it parks 0.1 m above its last or next contact (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 170 -->
    <ScalarVariable name="leftFoot.idlePose.x" valueReference="60" description="Pose of the left foot relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), x, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 171 -->
    <ScalarVariable name="leftFoot.idlePose.y" valueReference="61" description="Pose of the left foot relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), y, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <!-- index 172 -->
    <ScalarVariable name="leftFoot.idlePose.z" valueReference="62" description="Pose of the left foot relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), z, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="-0.7"/>
    </ScalarVariable>
    <!-- index 173 -->
    <ScalarVariable name="rightFoot.idlePose.x" valueReference="63" description="Pose of the right foot relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), x, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 174 -->
    <ScalarVariable name="rightFoot.idlePose.y" valueReference="64" description="Pose of the right foot relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), y, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="-0.1"/>
    </ScalarVariable>
    <!-- index 175 -->
    <ScalarVariable name="rightFoot.idlePose.z" valueReference="65" description="Pose of the right foot relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), z, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="-0.7"/>
    </ScalarVariable>
    <!-- index 176 -->
    <ScalarVariable name="leftHand.idlePose.x" valueReference="66" description="Pose of the left hand relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), x, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 177 -->
    <ScalarVariable name="leftHand.idlePose.y" valueReference="67" description="Pose of the left hand relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), y, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 178 -->
    <ScalarVariable name="leftHand.idlePose.z" valueReference="68" description="Pose of the left hand relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), z, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="-0.2"/>
    </ScalarVariable>
    <!-- index 179 -->
    <ScalarVariable name="rightHand.idlePose.x" valueReference="69" description="Pose of the right hand relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), x, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 180 -->
    <ScalarVariable name="rightHand.idlePose.y" valueReference="70" description="Pose of the right hand relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), y, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="-0.25"/>
    </ScalarVariable>
    <!-- index 181 -->
    <ScalarVariable name="rightHand.idlePose.z" valueReference="71" description="Pose of the right hand relative to the base when it has no pending landing (base frame: origin at the CoM, x along base.yaw, z up), z, -2 to 2 m (tunable)." causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="-0.2"/>
    </ScalarVariable>
    <!-- index 182 -->
    <ScalarVariable name="command.mode" valueReference="150" description="0 follow the plan (default); 1 walk by the velocity command (footsteps generated on a receding horizon); 2 stop: finish the current step, close the feet and stand. A switch takes effect at the next step boundary that can still be changed; any other value is refused and the previous command stays in force." causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 183 -->
    <ScalarVariable name="command.velocity.x" valueReference="151" description="Commanded base velocity in the base frame (x forward along base.yaw, y left), x; clamped to the step limits over the step duration (reported once); a non-finite value is refused." causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 184 -->
    <ScalarVariable name="command.velocity.y" valueReference="152" description="Commanded base velocity in the base frame (x forward along base.yaw, y left), y; clamped to the step limits over the step duration (reported once); a non-finite value is refused." causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 185 -->
    <ScalarVariable name="command.yawRate" valueReference="153" description="Commanded base yaw rate (positive: turning left); clamped to step.maxTurn over the step duration; a non-finite value is refused." causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 186 -->
    <ScalarVariable name="base.yaw" valueReference="240" description="Base (waist) yaw reference: the mean of the two feet&apos;s yaws (unwrapped, continuous through turns; the swing foot&apos;s yaw follows a cubic time law)." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 187 -->
    <ScalarVariable name="base.yawRate" valueReference="241" description="Rate of base.yaw." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 188 -->
    <ScalarVariable name="leftFoot.orientation.w" valueReference="320" description="Reference orientation of the left foot (limb frame to world) as a unit quaternion, w: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 189 -->
    <ScalarVariable name="leftFoot.orientation.x" valueReference="321" description="Reference orientation of the left foot (limb frame to world) as a unit quaternion, x: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 190 -->
    <ScalarVariable name="leftFoot.orientation.y" valueReference="322" description="Reference orientation of the left foot (limb frame to world) as a unit quaternion, y: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 191 -->
    <ScalarVariable name="leftFoot.orientation.z" valueReference="323" description="Reference orientation of the left foot (limb frame to world) as a unit quaternion, z: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 192 -->
    <ScalarVariable name="leftFoot.angularVelocity.x" valueReference="324" description="Reference angular velocity of the left foot (world frame), x; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 193 -->
    <ScalarVariable name="leftFoot.angularVelocity.y" valueReference="325" description="Reference angular velocity of the left foot (world frame), y; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 194 -->
    <ScalarVariable name="leftFoot.angularVelocity.z" valueReference="326" description="Reference angular velocity of the left foot (world frame), z; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 195 -->
    <ScalarVariable name="rightFoot.orientation.w" valueReference="370" description="Reference orientation of the right foot (limb frame to world) as a unit quaternion, w: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 196 -->
    <ScalarVariable name="rightFoot.orientation.x" valueReference="371" description="Reference orientation of the right foot (limb frame to world) as a unit quaternion, x: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 197 -->
    <ScalarVariable name="rightFoot.orientation.y" valueReference="372" description="Reference orientation of the right foot (limb frame to world) as a unit quaternion, y: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 198 -->
    <ScalarVariable name="rightFoot.orientation.z" valueReference="373" description="Reference orientation of the right foot (limb frame to world) as a unit quaternion, z: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 199 -->
    <ScalarVariable name="rightFoot.angularVelocity.x" valueReference="374" description="Reference angular velocity of the right foot (world frame), x; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 200 -->
    <ScalarVariable name="rightFoot.angularVelocity.y" valueReference="375" description="Reference angular velocity of the right foot (world frame), y; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 201 -->
    <ScalarVariable name="rightFoot.angularVelocity.z" valueReference="376" description="Reference angular velocity of the right foot (world frame), z; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 202 -->
    <ScalarVariable name="leftHand.orientation.w" valueReference="420" description="Reference orientation of the left hand (limb frame to world) as a unit quaternion, w: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 203 -->
    <ScalarVariable name="leftHand.orientation.x" valueReference="421" description="Reference orientation of the left hand (limb frame to world) as a unit quaternion, x: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 204 -->
    <ScalarVariable name="leftHand.orientation.y" valueReference="422" description="Reference orientation of the left hand (limb frame to world) as a unit quaternion, y: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 205 -->
    <ScalarVariable name="leftHand.orientation.z" valueReference="423" description="Reference orientation of the left hand (limb frame to world) as a unit quaternion, z: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 206 -->
    <ScalarVariable name="leftHand.angularVelocity.x" valueReference="424" description="Reference angular velocity of the left hand (world frame), x; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 207 -->
    <ScalarVariable name="leftHand.angularVelocity.y" valueReference="425" description="Reference angular velocity of the left hand (world frame), y; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 208 -->
    <ScalarVariable name="leftHand.angularVelocity.z" valueReference="426" description="Reference angular velocity of the left hand (world frame), z; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 209 -->
    <ScalarVariable name="rightHand.orientation.w" valueReference="470" description="Reference orientation of the right hand (limb frame to world) as a unit quaternion, w: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 210 -->
    <ScalarVariable name="rightHand.orientation.x" valueReference="471" description="Reference orientation of the right hand (limb frame to world) as a unit quaternion, x: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 211 -->
    <ScalarVariable name="rightHand.orientation.y" valueReference="472" description="Reference orientation of the right hand (limb frame to world) as a unit quaternion, y: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 212 -->
    <ScalarVariable name="rightHand.orientation.z" valueReference="473" description="Reference orientation of the right hand (limb frame to world) as a unit quaternion, z: the contact&apos;s (normal and yaw) while in contact, a slerp with a cubic time law during the swing, the landing orientation during the approach." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 213 -->
    <ScalarVariable name="rightHand.angularVelocity.x" valueReference="474" description="Reference angular velocity of the right hand (world frame), x; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 214 -->
    <ScalarVariable name="rightHand.angularVelocity.y" valueReference="475" description="Reference angular velocity of the right hand (world frame), y; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 215 -->
    <ScalarVariable name="rightHand.angularVelocity.z" valueReference="476" description="Reference angular velocity of the right hand (world frame), z; zero at lift-off and landing." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="186" dependencies=""/>
      <Unknown index="187" dependencies=""/>
      <Unknown index="188" dependencies=""/>
      <Unknown index="189" dependencies=""/>
      <Unknown index="190" dependencies=""/>
      <Unknown index="191" dependencies=""/>
      <Unknown index="192" dependencies=""/>
      <Unknown index="193" dependencies=""/>
      <Unknown index="194" dependencies=""/>
      <Unknown index="195" dependencies=""/>
      <Unknown index="196" dependencies=""/>
      <Unknown index="197" dependencies=""/>
      <Unknown index="198" dependencies=""/>
      <Unknown index="199" dependencies=""/>
      <Unknown index="200" dependencies=""/>
      <Unknown index="201" dependencies=""/>
      <Unknown index="202" dependencies=""/>
      <Unknown index="203" dependencies=""/>
      <Unknown index="204" dependencies=""/>
      <Unknown index="205" dependencies=""/>
      <Unknown index="206" dependencies=""/>
      <Unknown index="207" dependencies=""/>
      <Unknown index="208" dependencies=""/>
      <Unknown index="209" dependencies=""/>
      <Unknown index="210" dependencies=""/>
      <Unknown index="211" dependencies=""/>
      <Unknown index="212" dependencies=""/>
      <Unknown index="213" dependencies=""/>
      <Unknown index="214" dependencies=""/>
      <Unknown index="215" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="116" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="117" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="118" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="119" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="120" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="121" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="122" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="123" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="124" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="125" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="126" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="127" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="128" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="129" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="130" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="131" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="132" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="133" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="134" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="135" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="136" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="137" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="138" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="139" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="140" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="141" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="142" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="143" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="144" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="145" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="146" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="147" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="148" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="149" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="150" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="151" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="152" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="153" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="154" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="155" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="156" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="157" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="186" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="187" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="188" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="189" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="190" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="191" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="192" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="193" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="194" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="195" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="196" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="197" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="198" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="199" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="200" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="201" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="202" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="203" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="204" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="205" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="206" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="207" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="208" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="209" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="210" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="211" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="212" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="213" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="214" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
      <Unknown index="215" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 158 159 160 161 162 163 164 165 166 167 168 169 170 171 172 173 174 175 176 177 178 179 180 181"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
