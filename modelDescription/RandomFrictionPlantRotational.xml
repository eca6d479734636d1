<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RandomFrictionPlantRotational" guid="{4e0d68d5-0651-8c3f-ab5d-08df22df53cb}" description="A rotary axis with random friction: x1&apos; = x2, x2&apos; in a_max (u - V(t) F(x2)) with x1 the angle and a_max = torque_max/inertia, with stiction, friction-level process V and friction shape F, integrated exactly across stick-slip transitions." version="0.1.0" generationTool="rtoc 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RandomFrictionPlantRotational" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="s/rad">
      <BaseUnit s="1" rad="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="friction_model" description="Friction shape f(velocity), |f| &lt;= 1, scaled by the friction level V">
      <Enumeration>
        <Item name="coulomb" value="1" description="Coulomb: f = sign(velocity) [4]"/>
        <Item name="stribeck" value="2" description="Stribeck: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)), peak 1 at rest, c at high speed"/>
        <Item name="coulomb_viscous" value="3" description="Coulomb + bounded viscous: f = sign(z) min(1, c + k|z|)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="density" description="Density h of the friction level on [nu_min, nu_max]">
      <Enumeration>
        <Item name="uniform" value="1" description="Uniform on [nu_min, nu_max]"/>
        <Item name="truncated_normal" value="2" description="Normal (density_mean, density_std) truncated to [nu_min, nu_max]"/>
        <Item name="beta" value="3" description="Beta (beta_a, beta_b) stretched onto [nu_min, nu_max]"/>
        <Item name="triangular" value="4" description="Triangular on [nu_min, nu_max] with mode triangular_mode"/>
        <Item name="empirical" value="5" description="Kernel density estimate from density_samples"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="process" description="Friction-level process V(t), values in [nu_min, nu_max]">
      <Enumeration>
        <Item name="constant" value="1" description="V = nu, one draw from the density at initialisation"/>
        <Item name="ou" value="2" description="Stationary, continuous, marginal density exactly h: V = H^-1(Phi(Y)), Y Ornstein-Uhlenbeck with correlation time tau"/>
        <Item name="position" value="3" description="Varies along the guideway: V = H^-1(Phi(G(position))), G Gaussian with correlation length ell"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events of the model: switches, arrivals, initialisation summaries."/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning, with the reason."/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason (always logged while any logging is on)."/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (a contained panic), with the reason."/>
    <Category name="logAll" description="Everything above."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="torque" valueReference="0" description="Torque on the shaft (N.m), u torque_max, held over the communication step: the controller&apos;s demand (output), the plant&apos;s actuator torque (input); connect the controller&apos;s torque to the plant&apos;s." causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="angle" valueReference="1" description="Angle x1 of the shaft (rad): the plant&apos;s output, the controller&apos;s measured input; connect the plant&apos;s angle to the controller&apos;s." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="angular_velocity" valueReference="2" description="Angular velocity x2 of the shaft (rad/s): the plant&apos;s output, the controller&apos;s measured input; connect the plant&apos;s angular_velocity to the controller&apos;s." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="angular_acceleration" valueReference="3" description="Angular acceleration x2&apos; (rad/s2) under the current torque: a_max (u - V f(x2)) while slipping, 0 while stuck." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="friction_torque" valueReference="4" description="Friction torque on the shaft (N.m), opposing the rotation: -torque_max V f(angular velocity) while slipping; while stuck, the static reaction that balances the torque." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="nu" valueReference="5" description="The current friction level V(t), in [nu_min, nu_max]." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="stuck" valueReference="6" description="True while the shaft is at rest and held by stiction (|u| &lt;= stiction max(V, 0))." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="inertia" valueReference="7" description="Moment of inertia J of the rotating parts about the axis (kg.m2), 0 &lt; inertia. With torque_max it sets the largest angular acceleration a_max = torque_max/inertia." causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="1.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="torque_max" valueReference="8" description="Actuator torque limit (N.m), 0 &lt; torque_max: the torque at u = +-1. Friction is a fraction of it: friction torque = torque_max V f(angular velocity)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="1.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="angle_start" valueReference="9" description="Initial angle x1(0) (rad)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="angular_velocity_start" valueReference="10" description="Initial angular velocity x2(0) (rad/s)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="friction_model" valueReference="11" description="Friction shape f(angular velocity): coulomb (sign), stribeck (peak 1 at rest falling to coulomb_ratio) or coulomb_viscous (coulomb_ratio + viscous_k|angular velocity|, at most 1)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="friction_model" start="1"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="coulomb_ratio" valueReference="12" description="Coulomb share c of the shape: the high-speed value of f for stribeck (0 &lt; c &lt;= 1), its value at rest for coulomb_viscous (0 &lt;= c &lt;= 1). Unused by coulomb." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="stribeck_velocity" valueReference="13" description="Stribeck angular velocity z_s (rad/s), &gt; 0: the speed over which static friction falls to Coulomb friction (stribeck only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="stribeck_exponent" valueReference="14" description="Stribeck exponent delta, &gt; 0: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)); 2 = Gaussian fall (stribeck only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="viscous_k" valueReference="15" description="Viscous slope k (s/rad), &gt;= 0: f = sign(z) min(1, c + k|z|), z the angular velocity (coulomb_viscous only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="stiction" valueReference="16" description="Stiction factor s, &gt;= 0: at rest the shaft stays stuck while |u| &lt;= s max(V, 0) and breaks away once |u| exceeds it; 1 = static friction equal to the peak slipping friction." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="nu_min" valueReference="17" description="Lower bound nu- of the friction level V (friction torque / torque_max at f = 1), -1 &lt; nu_min &lt;= nu_max." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="nu_max" valueReference="18" description="Upper bound nu+ of the friction level V, nu_min &lt;= nu_max &lt; 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="density" valueReference="19" description="Density h of the friction level on [nu_min, nu_max]: uniform, truncated_normal (density_mean, density_std), beta (beta_a, beta_b), triangular (triangular_mode) or empirical (density_samples)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="density" start="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="density_mean" valueReference="20" description="Mean of the normal before truncation to [nu_min, nu_max] (truncated_normal only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="density_std" valueReference="21" description="Standard deviation of the normal before truncation, &gt; 0 (truncated_normal only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="beta_a" valueReference="22" description="Shape parameter a of the beta density, &gt; 0 (beta only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="beta_b" valueReference="23" description="Shape parameter b of the beta density, &gt; 0 (beta only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="triangular_mode" valueReference="24" description="Mode of the triangular density, nu_min &lt;= triangular_mode &lt;= nu_max (triangular only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="density_samples" valueReference="25" description="Observed friction levels for the empirical density: comma-separated numbers in [nu_min, nu_max], at least two, e.g. &quot;0.25, 0.31, 0.29&quot; (empirical only)." causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="process" valueReference="26" description="Friction-level process V(t): constant (one draw from the density at initialisation), ou (stationary with marginal density h, correlation time tau) or position (varies with the angle of the shaft, correlation angle ell)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="process" start="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="tau" valueReference="27" description="Correlation time of the ou process (s), &gt;= 1e-5 (process = ou only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" start="1.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="ell" valueReference="28" description="Correlation angle of the process that varies with the angle (rad), &gt;= 1e-5 (process = position only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="1e-5" start="0.5"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="seed" valueReference="29" description="Seed (&gt;= 0) of the friction-level process: the same seed gives the same realisation whatever the communication step." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="actuator_time_constant" valueReference="30" description="Time constant T_a (s), &gt;= 0, of a first-order lag T_a T&apos; = torque - T between the torque input and the shaft; 0 = no lag." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="tolerance" valueReference="31" description="Relative tolerance of the integrator and its event location, 1e-14 &lt;= tolerance &lt;= 0.1; 0 = the tolerance the master gives the experiment (fmi2SetupExperiment, fmi3EnterInitializationMode) when it defines one, else 1e-9." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="0.1" start="1e-9"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="dead_time" valueReference="32" description="Dead time d (s), 0 &lt;= d &lt;= 1: the torque on the shaft at t follows the torque input set at t - d (then the lag, if any); before the start time plus d it is 0; 0 = none." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="encoder_resolution" valueReference="33" description="Resolution of the angle encoder (rad), &gt;= 0: the measured angle is quantised to multiples of it; 0 = exact." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="angle_noise" valueReference="34" description="Standard deviation of the angle sensor&apos;s noise (rad), &gt;= 0; 0 = exact readings." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="angular_velocity_noise" valueReference="35" description="Standard deviation of the angular velocity sensor&apos;s noise (rad/s), &gt;= 0; 0 = exact readings." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="measured_angle" valueReference="36" description="The angle as measured (rad): the true angle with the sensor&apos;s noise and quantisation." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="measured_angular_velocity" valueReference="37" description="The angular velocity as measured (rad/s): the true angular velocity with the sensor&apos;s noise." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="" dependenciesKind=""/>
      <Unknown index="3" dependencies="" dependenciesKind=""/>
      <Unknown index="4" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="5" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies="" dependenciesKind=""/>
      <Unknown index="7" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="37" dependencies="" dependenciesKind=""/>
      <Unknown index="38" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
