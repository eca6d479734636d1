<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="RandomFrictionPlant" instantiationToken="{82681a7d-fdd1-8084-8b41-4ae0b5864a75}" description="A mass on a guideway with random friction: x1&apos; = x2, x2&apos; in a_max (u - V(t) F(x2)), with stiction, friction-level process V and friction shape F, integrated exactly across stick-slip transitions." version="0.1.0" generationTool="rtoc 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="RandomFrictionPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="friction_model" description="Friction shape f(velocity), |f| &lt;= 1, scaled by the friction level V">
      <Item name="coulomb" value="1" description="Coulomb: f = sign(velocity) [4]"/>
      <Item name="stribeck" value="2" description="Stribeck: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)), peak 1 at rest, c at high speed"/>
      <Item name="coulomb_viscous" value="3" description="Coulomb + bounded viscous: f = sign(z) min(1, c + k|z|)"/>
    </EnumerationType>
    <EnumerationType name="density" description="Density h of the friction level on [nu_min, nu_max]">
      <Item name="uniform" value="1" description="Uniform on [nu_min, nu_max]"/>
      <Item name="truncated_normal" value="2" description="Normal (density_mean, density_std) truncated to [nu_min, nu_max]"/>
      <Item name="beta" value="3" description="Beta (beta_a, beta_b) stretched onto [nu_min, nu_max]"/>
      <Item name="triangular" value="4" description="Triangular on [nu_min, nu_max] with mode triangular_mode"/>
      <Item name="empirical" value="5" description="Kernel density estimate from density_samples"/>
    </EnumerationType>
    <EnumerationType name="process" description="Friction-level process V(t), values in [nu_min, nu_max]">
      <Item name="constant" value="1" description="V = nu, one draw from the density at initialisation"/>
      <Item name="ou" value="2" description="Stationary, continuous, marginal density exactly h: V = H^-1(Phi(Y)), Y Ornstein-Uhlenbeck with correlation time tau"/>
      <Item name="position" value="3" description="Varies along the guideway: V = H^-1(Phi(G(position))), G Gaussian with correlation length ell"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events of the model: switches, arrivals, initialisation summaries."/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning, with the reason."/>
    <Category name="logStatusError" description="Calls that returned fmi3Error, with the reason (always logged while any logging is on)."/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal (a contained panic), with the reason."/>
    <Category name="logAll" description="Everything above."/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="38" description="Simulation time." causality="independent" variability="continuous" unit="s"/>
    <Float64 name="force" valueReference="0" description="Actuator force F on the body (N), held over the communication step; connect the controller&apos;s force. u = force/force_max." causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="position" valueReference="1" description="Position x1 of the body (m)." causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="velocity" valueReference="2" description="Velocity x2 of the body (m/s)." causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="acceleration" valueReference="3" description="Acceleration x2&apos; (m/s2) under the current force: a_max (u - V f(x2)) while sliding, 0 while stuck." causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="friction_force" valueReference="4" description="Friction force on the body (N), opposing the motion: -force_max V f(velocity) while sliding; while stuck, the static reaction that balances the force." causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="nu" valueReference="5" description="The current friction level V(t), in [nu_min, nu_max]." causality="output" variability="continuous" initial="calculated"/>
    <Boolean name="stuck" valueReference="6" description="True while the body is at rest and held by stiction (|u| &lt;= stiction max(V, 0))." causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="mass" valueReference="7" description="Mass m of the moving body (kg), 0 &lt; mass. With force_max it sets the largest acceleration a_max = force_max/mass." causality="parameter" variability="fixed" initial="exact" unit="kg" start="1.0"/>
    <Float64 name="force_max" valueReference="8" description="Actuator force limit (N), 0 &lt; force_max: the force at u = +-1. Friction is a fraction of it: friction force = force_max V f(velocity)." causality="parameter" variability="fixed" initial="exact" unit="N" start="1.0"/>
    <Float64 name="position_start" valueReference="9" description="Initial position x1(0) (m)." causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0"/>
    <Float64 name="velocity_start" valueReference="10" description="Initial velocity x2(0) (m/s)." causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0.0"/>
    <Enumeration name="friction_model" valueReference="11" description="Friction shape f(velocity): coulomb (sign), stribeck (peak 1 at rest falling to coulomb_ratio) or coulomb_viscous (coulomb_ratio + viscous_k|velocity|, at most 1)." causality="parameter" variability="fixed" initial="exact" declaredType="friction_model" start="1"/>
    <Float64 name="coulomb_ratio" valueReference="12" description="Coulomb share c of the shape: the high-speed value of f for stribeck (0 &lt; c &lt;= 1), its value at rest for coulomb_viscous (0 &lt;= c &lt;= 1). Unused by coulomb." causality="parameter" variability="fixed" initial="exact" min="0.0" max="1.0" start="0.5"/>
    <Float64 name="stribeck_velocity" valueReference="13" description="Stribeck velocity z_s (m/s), &gt; 0: the speed over which static friction falls to Coulomb friction (stribeck only)." causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0.1"/>
    <Float64 name="stribeck_exponent" valueReference="14" description="Stribeck exponent delta, &gt; 0: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)); 2 = Gaussian fall (stribeck only)." causality="parameter" variability="fixed" initial="exact" start="2.0"/>
    <Float64 name="viscous_k" valueReference="15" description="Viscous slope k (s/m), &gt;= 0: f = sign(z) min(1, c + k|z|) (coulomb_viscous only)." causality="parameter" variability="fixed" initial="exact" unit="s/m" min="0.0" start="1.0"/>
    <Float64 name="stiction" valueReference="16" description="Stiction factor s, &gt;= 0: at rest the body stays stuck while |u| &lt;= s max(V, 0) and breaks away once |u| exceeds it; 1 = static friction equal to the peak sliding friction." causality="parameter" variability="fixed" initial="exact" min="0.0" start="1.0"/>
    <Float64 name="nu_min" valueReference="17" description="Lower bound nu- of the friction level V (friction force / force_max at f = 1), -1 &lt; nu_min &lt;= nu_max." causality="parameter" variability="fixed" initial="exact" start="0.2"/>
    <Float64 name="nu_max" valueReference="18" description="Upper bound nu+ of the friction level V, nu_min &lt;= nu_max &lt; 1." causality="parameter" variability="fixed" initial="exact" start="0.4"/>
    <Enumeration name="density" valueReference="19" description="Density h of the friction level on [nu_min, nu_max]: uniform, truncated_normal (density_mean, density_std), beta (beta_a, beta_b), triangular (triangular_mode) or empirical (density_samples)." causality="parameter" variability="fixed" initial="exact" declaredType="density" start="1"/>
    <Float64 name="density_mean" valueReference="20" description="Mean of the normal before truncation to [nu_min, nu_max] (truncated_normal only)." causality="parameter" variability="fixed" initial="exact" start="0.3"/>
    <Float64 name="density_std" valueReference="21" description="Standard deviation of the normal before truncation, &gt; 0 (truncated_normal only)." causality="parameter" variability="fixed" initial="exact" start="0.05"/>
    <Float64 name="beta_a" valueReference="22" description="Shape parameter a of the beta density, &gt; 0 (beta only)." causality="parameter" variability="fixed" initial="exact" start="2.0"/>
    <Float64 name="beta_b" valueReference="23" description="Shape parameter b of the beta density, &gt; 0 (beta only)." causality="parameter" variability="fixed" initial="exact" start="2.0"/>
    <Float64 name="triangular_mode" valueReference="24" description="Mode of the triangular density, nu_min &lt;= triangular_mode &lt;= nu_max (triangular only)." causality="parameter" variability="fixed" initial="exact" start="0.3"/>
    <String name="density_samples" valueReference="25" description="Observed friction levels for the empirical density: comma-separated numbers in [nu_min, nu_max], at least two, e.g. &quot;0.25, 0.31, 0.29&quot; (empirical only)." causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <Enumeration name="process" valueReference="26" description="Friction-level process V(t): constant (one draw from the density at initialisation), ou (stationary with marginal density h, correlation time tau) or position (varies along the guideway, correlation length ell)." causality="parameter" variability="fixed" initial="exact" declaredType="process" start="1"/>
    <Float64 name="tau" valueReference="27" description="Correlation time of the ou process (s), &gt;= 1e-5 (process = ou only)." causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-5" start="1.0"/>
    <Float64 name="ell" valueReference="28" description="Correlation length of the position process (m), &gt;= 1e-5 (process = position only)." causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-5" start="0.5"/>
    <Int32 name="seed" valueReference="29" description="Seed (&gt;= 0) of the friction-level process: the same seed gives the same realisation whatever the communication step." causality="parameter" variability="fixed" initial="exact" min="0" start="1"/>
    <Float64 name="actuator_time_constant" valueReference="30" description="Time constant T_a (s), &gt;= 0, of a first-order lag T_a F&apos; = force - F between the force input and the body; 0 = no lag." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" start="0.0"/>
    <Float64 name="tolerance" valueReference="31" description="Relative tolerance of the integrator and its event location, 1e-14 &lt;= tolerance &lt;= 0.1; 0 = the tolerance the master gives the experiment (fmi2SetupExperiment, fmi3EnterInitializationMode) when it defines one, else 1e-9." causality="parameter" variability="fixed" initial="exact" min="0.0" max="0.1" start="1e-9"/>
    <Float64 name="dead_time" valueReference="32" description="Dead time T_d (s), 0 &lt;= T_d &lt;= 1, before the actuator lag: the force acting at t is the force input held at t - T_d; 0 before start time + T_d (the drive was off before the simulation); 0 = none." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="encoder_resolution" valueReference="33" description="Resolution r (m), &gt;= 0, of the position encoder: measured_position is rounded to the nearest multiple of r (error within +-r/2); 0 = no quantisation." causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.0"/>
    <Float64 name="position_noise" valueReference="34" description="Standard deviation (m), &gt;= 0, of the white Gaussian noise on measured_position (added before the quantisation), one draw per communication point from the seed; 0 = none." causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.0"/>
    <Float64 name="velocity_noise" valueReference="35" description="Standard deviation (m/s), &gt;= 0, of the white Gaussian noise on measured_velocity, one draw per communication point from the seed; 0 = none." causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0.0" start="0.0"/>
    <Float64 name="measured_position" valueReference="36" description="The encoder&apos;s reading of the position (m): position plus noise (position_noise), quantised to encoder_resolution; equal to position with exact sensors. Connect it to the controller&apos;s position." causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="measured_velocity" valueReference="37" description="The reading of the velocity (m/s): velocity plus noise (velocity_noise); equal to velocity with exact sensors. Connect it to the controller&apos;s velocity." causality="output" variability="continuous" initial="calculated" unit="m/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="" dependenciesKind=""/>
    <Output valueReference="2" dependencies="" dependenciesKind=""/>
    <Output valueReference="3" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="4" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="5" dependencies="" dependenciesKind=""/>
    <Output valueReference="6" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="36" dependencies="" dependenciesKind=""/>
    <Output valueReference="37" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
  </ModelStructure>
</fmiModelDescription>
