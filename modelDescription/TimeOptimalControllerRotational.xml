<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TimeOptimalControllerRotational" guid="{cc74d892-877c-8d99-9e24-5124da9a4800}" description="Random time-optimal control (Kulczycki) of a rotary axis with uncertain friction: a sampled feedback law with direct feedthrough from angle and angular velocity to the torque demand, or an open-loop profile." version="0.1.0" generationTool="rtoc 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TimeOptimalControllerRotational" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="structure" description="Control structure (paper section 4)">
      <Enumeration>
        <Item name="open_loop_expected_control" value="1" description="Example 9: open loop, the expected value of the time-optimal controls of mc_samples realisations (needs actuator = proportional)"/>
        <Item name="open_loop_expected_switching" value="2" description="Example 10: open loop bang-bang, switching at the expected switching time and stopping at the expected arrival time"/>
        <Item name="closed_loop_bang_bang" value="3" description="Example 11: closed-loop bang-bang on the switching curve of the estimate nu_hat"/>
        <Item name="closed_loop_continuous" value="4" description="Example 12: closed loop, continuous control in the band between the nu_hat and nu_tilde curves (needs actuator = proportional)"/>
        <Item name="closed_loop_boundary_layer" value="5" description="Extension (not in the paper): control going linearly from -1 to +1 across the band, continuous, no overshoot, no chattering (needs actuator = proportional)"/>
      </Enumeration>
    </SimpleType>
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
    <SimpleType name="rule" description="Decision rule for the friction-level estimate nu_hat (paper Example 11)">
      <Enumeration>
        <Item name="bayes" value="1" description="Bayes: the quantile of order loss_p/(loss_p + loss_q) of the density [44]"/>
        <Item name="minimax_no_overshoot" value="2" description="Minimax, over-regulation forbidden: nu_hat = nu_min (sliding, never overshoot) [39]"/>
        <Item name="minimax_no_sliding" value="3" description="Minimax, under-estimation forbidden: nu_hat = nu_max (overshoot, never slide) [40]"/>
        <Item name="minimax" value="4" description="Minimax with both losses finite: nu_hat = (loss_p nu_max + loss_q nu_min)/(loss_p + loss_q) [37]"/>
        <Item name="fixed" value="5" description="nu_hat = nu_hat_fixed, given by the user"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="process" description="Friction-level process V(t), values in [nu_min, nu_max]">
      <Enumeration>
        <Item name="constant" value="1" description="V = nu, one draw from the density at initialisation"/>
        <Item name="ou" value="2" description="Stationary, continuous, marginal density exactly h: V = H^-1(Phi(Y)), Y Ornstein-Uhlenbeck with correlation time tau"/>
        <Item name="position" value="3" description="Varies along the guideway: V = H^-1(Phi(G(position))), G Gaussian with correlation length ell"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="actuator" description="Actuator type: what values of u it can apply">
      <Enumeration>
        <Item name="proportional" value="1" description="Any u in [-1, 1]: a switch inside a step is applied as the step-average (duty cycle), so it lands on time"/>
        <Item name="on_off" value="2" description="Only u = -1, 0, +1: the paper&apos;s +-1 actuator, with its chattering"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="adaptation" description="Adaptive estimate of the friction level (beyond the paper)">
      <Enumeration>
        <Item name="none" value="1" description="nu_hat from the rule and the prior density, fixed before the manoeuvre (the paper&apos;s method)"/>
        <Item name="posterior" value="2" description="nu_hat from the rule applied to the posterior of the level given the velocity readings, updated every step (closed-loop structures, rule other than fixed)"/>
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
    <ScalarVariable name="angle" valueReference="0" description="Angle x1 of the shaft (rad): the plant&apos;s output, the controller&apos;s measured input; connect the plant&apos;s angle to the controller&apos;s." causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="angular_velocity" valueReference="1" description="Angular velocity x2 of the shaft (rad/s): the plant&apos;s output, the controller&apos;s measured input; connect the plant&apos;s angular_velocity to the controller&apos;s." causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="target_angle" valueReference="2" description="Target angle p_f (rad). Changing it starts a new manoeuvre." causality="input" variability="continuous">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="target_angular_velocity" valueReference="3" description="Target angular velocity w_f (rad/s) when passing target_angle; 0 = come to rest there [60]." causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="u" valueReference="4" description="Normalised control u = torque/torque_max in [-1, 1], held over the communication step; on a proportional actuator the step-average of the switched control." causality="output" variability="continuous" initial="calculated">
      <Real min="-1.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="torque" valueReference="5" description="Torque on the shaft (N.m), u torque_max, held over the communication step: the controller&apos;s demand (output), the plant&apos;s actuator torque (input); connect the controller&apos;s torque to the plant&apos;s." causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="region" valueReference="6" description="Where the state is (Theorem 8): -2 = R- (right of the switching region, u = -1), -1 = Q- (switching region, angular velocity &gt; 0), 0 = at the target, 1 = Q+ (switching region, angular velocity &lt; 0), 2 = R+ (left of it, u = +1)." causality="output" variability="discrete" initial="calculated">
      <Integer min="-2" max="2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="reached" valueReference="7" description="True while the state is within angle_tolerance and angular_velocity_tolerance of the target; the controller then holds it there." causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="nu_hat" valueReference="8" description="The friction-level estimate nu_hat in use, from the decision rule (dimensionless, in (-1, 1))." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="switch_count" valueReference="9" description="Number of sign changes of u since the start of the simulation." causality="output" variability="discrete" initial="calculated">
      <Integer min="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="structure" valueReference="10" description="Control structure: open_loop_expected_control (Ex. 9), open_loop_expected_switching (Ex. 10), closed_loop_bang_bang (Ex. 11), closed_loop_continuous (Ex. 12) or closed_loop_boundary_layer (extension)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="structure" start="3"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="actuator" valueReference="11" description="Actuator: proportional (any u in [-1, 1]; switches inside a step are applied as duty cycles) or on_off (u in {-1, 0, 1} only)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="actuator" start="1"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="sample_period" valueReference="12" description="Sample period h (s), &gt;= 0, the controller&apos;s prediction horizon before its first step; 0 = the last communication step size." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="inertia" valueReference="13" description="Moment of inertia J of the rotating parts about the axis (kg.m2), 0 &lt; inertia. With torque_max it sets the largest angular acceleration a_max = torque_max/inertia." causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="1.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="torque_max" valueReference="14" description="Actuator torque limit (N.m), 0 &lt; torque_max: the torque at u = +-1. Friction is a fraction of it: friction torque = torque_max V f(angular velocity)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="1.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="friction_model" valueReference="15" description="Friction shape f(angular velocity): coulomb (sign), stribeck (peak 1 at rest falling to coulomb_ratio) or coulomb_viscous (coulomb_ratio + viscous_k|angular velocity|, at most 1)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="friction_model" start="1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="coulomb_ratio" valueReference="16" description="Coulomb share c of the shape: the high-speed value of f for stribeck (0 &lt; c &lt;= 1), its value at rest for coulomb_viscous (0 &lt;= c &lt;= 1). Unused by coulomb." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="stribeck_velocity" valueReference="17" description="Stribeck angular velocity z_s (rad/s), &gt; 0: the speed over which static friction falls to Coulomb friction (stribeck only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="stribeck_exponent" valueReference="18" description="Stribeck exponent delta, &gt; 0: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)); 2 = Gaussian fall (stribeck only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="viscous_k" valueReference="19" description="Viscous slope k (s/rad), &gt;= 0: f = sign(z) min(1, c + k|z|), z the angular velocity (coulomb_viscous only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/rad" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="stiction" valueReference="20" description="Stiction factor s, &gt;= 0: at rest the shaft stays stuck while |u| &lt;= s max(V, 0) and breaks away once |u| exceeds it; 1 = static friction equal to the peak slipping friction." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="nu_min" valueReference="21" description="Lower bound nu- of the friction level V (friction torque / torque_max at f = 1), -1 &lt; nu_min &lt;= nu_max." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="nu_max" valueReference="22" description="Upper bound nu+ of the friction level V, nu_min &lt;= nu_max &lt; 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="density" valueReference="23" description="Density h of the friction level on [nu_min, nu_max]: uniform, truncated_normal (density_mean, density_std), beta (beta_a, beta_b), triangular (triangular_mode) or empirical (density_samples)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="density" start="1"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="density_mean" valueReference="24" description="Mean of the normal before truncation to [nu_min, nu_max] (truncated_normal only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="density_std" valueReference="25" description="Standard deviation of the normal before truncation, &gt; 0 (truncated_normal only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="beta_a" valueReference="26" description="Shape parameter a of the beta density, &gt; 0 (beta only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="beta_b" valueReference="27" description="Shape parameter b of the beta density, &gt; 0 (beta only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="triangular_mode" valueReference="28" description="Mode of the triangular density, nu_min &lt;= triangular_mode &lt;= nu_max (triangular only)." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="density_samples" valueReference="29" description="Observed friction levels for the empirical density: comma-separated numbers in [nu_min, nu_max], at least two, e.g. &quot;0.25, 0.31, 0.29&quot; (empirical only)." causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="rule" valueReference="30" description="Decision rule for nu_hat: bayes, minimax_no_overshoot (nu_min), minimax_no_sliding (nu_max), minimax or fixed (nu_hat_fixed)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="rule" start="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="loss_p" valueReference="31" description="Loss weight p &gt; 0 of an estimate that is too low (sliding, slower arrival) [36]." causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="loss_q" valueReference="32" description="Loss weight q &gt; 0 of an estimate that is too high (over-regulation, overshoot) [36]." causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="nu_hat_fixed" valueReference="33" description="The estimate nu_hat for rule = fixed, -1 &lt; nu_hat_fixed &lt; 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="nu_tilde_offset" valueReference="34" description="Band width nu_hat - nu_tilde &gt; 0 of the continuous structures, grows with the plant&apos;s delay (Ex. 12); needs nu_tilde &gt; -1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="velocity_limit" valueReference="35" description="Angular velocity limit b (rad/s), &gt;= 0: u = -1 above b, +1 below -b [56]-[59]; 0 = no limit." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="velocity_limit_tilde" valueReference="36" description="Soft angular velocity limit b_tilde (rad/s), 0 &lt;= b_tilde &lt;= b: between b_tilde and b the control ramps to -+1, so the cruise speed settles without chattering; 0 = same as velocity_limit (a hard limit)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="angle_tolerance" valueReference="37" description="Arrival tolerance on the angle (rad), &gt; 0: the target is reached within it." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.001"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="angular_velocity_tolerance" valueReference="38" description="Arrival tolerance on the angular velocity (rad/s), &gt; 0." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.001"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="start_angle" valueReference="39" description="Start angle x1(0) (rad) for which the open-loop structures plan their control." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="start_angular_velocity" valueReference="40" description="Start angular velocity x2(0) (rad/s) for which the open-loop structures plan their control." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="process" valueReference="41" description="Friction-level process V(t): constant (one draw from the density at initialisation), ou (stationary with marginal density h, correlation time tau) or position (varies with the angle of the shaft, correlation angle ell)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="process" start="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="tau" valueReference="42" description="Correlation time of the ou process (s), &gt;= 1e-5 (process = ou only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" start="1.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="ell" valueReference="43" description="Correlation angle of the process that varies with the angle (rad), &gt;= 1e-5 (process = position only)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="1e-5" start="0.5"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="mc_samples" valueReference="44" description="Number N &gt;= 1 of friction realisations the open-loop structures average over." causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" start="1000"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="seed" valueReference="45" description="Seed (&gt;= 0) of the random generator of the realisations (open-loop structures): the same seed gives the same control." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="1"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="adaptation" valueReference="46" description="Adaptive estimate: none (nu_hat fixed before the manoeuvre by the rule, the paper&apos;s method) or posterior (the rule applied to the posterior of the level given the angular velocity readings, every step; closed-loop structures, any rule but fixed; behind a dead time or a lag it models the torque that reaches the shaft; it needs a speed sensor, velocity_input = true)." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="adaptation" start="1"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="credibility" valueReference="47" description="Level of the posterior&apos;s credible bounds, 0.5 &lt; credibility &lt; 1 (adaptation = posterior): minimax_no_overshoot takes the lower bound, so the estimate stays below the true level with this probability; minimax_no_sliding the upper." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.999"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="adaptation_noise" valueReference="48" description="Standard deviation (rad/s), &gt; 0, of an angular velocity reading as the adaptive estimate assumes it when angular_velocity_noise is 0: a small model noise for exact readings (a noisy sensor is described by angular_velocity_noise)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0001"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="nu_mean" valueReference="49" description="Posterior mean of the friction level (adaptation = posterior; with none, the prior&apos;s mean)." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="nu_std" valueReference="50" description="Posterior standard deviation of the friction level (adaptation = posterior; with none, the prior&apos;s)." causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="dead_time" valueReference="51" description="Dead time d (s), 0 &lt;= d &lt;= 1 and at most 1000 communication steps, between the torque output and the torque on the shaft (fieldbus cycle, computation): the controller predicts the state at the instant its output takes effect; 0 = none." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="actuator_time_constant" valueReference="52" description="Time constant T_a (s), 0 &lt;= T_a &lt;= 1, of the drive&apos;s first-order torque lag (current loop) T_a T&apos; = torque - T: the controller switches so that the lagged torque switches where the law wants; 0 = none." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="angle_noise" valueReference="53" description="Standard deviation (rad), &gt;= 0, of the angle input as a reading (sensor noise; for an encoder of resolution r include r/sqrt(12)): &gt; 0 turns on the state estimator; 0 = exact." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="angular_velocity_noise" valueReference="54" description="Standard deviation (rad/s), &gt;= 0, of the angular_velocity input as a reading: &gt; 0 turns on the state estimator (with adaptation = posterior, the adaptive estimate&apos;s likelihood of the readings instead of adaptation_noise); 0 = exact." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="velocity_input" valueReference="55" description="True: the angular_velocity input is a reading of the shaft&apos;s speed. False: the axis has no speed sensor, the angular_velocity input is ignored and the speed is estimated from the angles (needs angle_noise &gt; 0)." causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="angle_estimate" valueReference="56" description="The angle (rad) the law acts on: the estimate from the readings, predicted to the instant the output takes effect (the angle input itself in the ideal loop and with adaptation = posterior on noisy readings alone)." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="angular_velocity_estimate" valueReference="57" description="The angular velocity (rad/s) the law acts on: the estimate from the readings, predicted to the instant the output takes effect (the angular_velocity input itself in the ideal loop and with adaptation = posterior on noisy readings alone, whose fitted angular_velocity is internal)." causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="50" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="51" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="57" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
