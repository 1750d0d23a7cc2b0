<?xml version="1.0"?>
<!-- A constant measured through a noisy sensor, sampled at 1 kHz and smoothed by a
     first-order low-pass filter.

     The sensor reads c plus Gaussian noise n(k) of variance sigma2, a new sample every Ts
     (RandomNumber, seeded: the same numbers on every run). The filter is the discretized
     lag of time constant tau, a = exp(-Ts/tau):
         y(k) = a y(k-1) + (1 - a) u(k),   Y(z)/U(z) = (1 - a) z / (z - a),
     unit gain at DC. After its transient (a^k: gone long before t_settle = 1 s, a^1000 =
     e^-100), y is c plus an AR(1) process of variance
         var_y = sigma2 (1 - a)^2 / (1 - a^2) = sigma2 (1 - a) / (1 + a) = 0.05 sigma2
     (the filter passes 5 % of the noise power), so the numbers it must give, over the
     N = 10^6 samples of [t_settle, t_settle + T_avg]:
       mean_y     c = 2 V;
       rms_error  sqrt(var_y) = 0.02236 V (error = y - c);
       rms_noise  sqrt(sigma2) = 0.1 V, the unfiltered noise, for comparison.
     They are statistics of a finite run, so they hold within statistical bounds, not
     exactly (tests/examples_test.cpp checks at 4 standard deviations of each estimate):
       sd(mean_y)      = sqrt(var_y (1 + a)/(1 - a) / N) = sqrt(sigma2 / N)   = 1.0e-4 V
       sd(rms_error^2) = var_y sqrt(2 (1 + a^2)/(1 - a^2) / N)                = 0.45 % of var_y
       sd(rms_noise^2) = sigma2 sqrt(2 / N)                                   = 0.14 % of sigma2
     (an AR(1) of coefficient a has autocorrelation a^|j|: the sums over j of a^|j| and
     a^2|j| give the factors). The metrics of a held signal are exact sums over its
     samples, so the bounds are the whole error. -->
<diagram name="noisy_measurement" format="1">
  <parameters>
    <parameter name="c" value="2"/>             <!-- the true value [V] -->
    <parameter name="sigma2" value="0.01"/>     <!-- noise variance [V^2] -->
    <parameter name="seed" value="2026"/>
    <parameter name="Ts" value="1e-3"/>         <!-- sample time [s] -->
    <parameter name="tau" value="0.01"/>        <!-- filter time constant [s] -->
    <parameter name="a" value="exp(-Ts/tau)"/>  <!-- the filter's pole -->
    <parameter name="t_settle" value="1"/>      <!-- the averages start here [s] -->
    <parameter name="T_avg" value="1000"/>      <!-- and last this long: 10^6 samples [s] -->
  </parameters>
  <!-- Discrete blocks only: the run steps from hit to hit, 1 ms. -->
  <simulation stop="t_settle + T_avg"/>

  <block type="Constant" name="true_value" value="c"/>
  <block type="RandomNumber" name="sensor_noise" mean="0" variance="sigma2" seed="seed"
         sample_time="Ts"/>
  <block type="Sum" name="measured" signs="++"/>
  <block type="DiscreteTransferFunction" name="filter" numerator="1 - a, 0"
         denominator="1, -a" sample_time="Ts"/>
  <block type="Sum" name="error" signs="+-"/>

  <connect from="true_value" to="measured.1"/>
  <connect from="sensor_noise" to="measured.2"/>
  <connect from="measured" to="filter"/>
  <connect from="filter" to="error.1"/>
  <connect from="true_value" to="error.2"/>

  <!-- Every 10th sample is enough to plot; the metrics read every sample. -->
  <log signal="measured" name="u" every="0.01"/>
  <log signal="filter" name="y" every="0.01"/>

  <metric name="mean_y" signal="filter" reduce="mean" from="t_settle"/>
  <metric name="rms_error" signal="error" reduce="rms" from="t_settle"/>
  <metric name="rms_noise" signal="sensor_noise" reduce="rms" from="t_settle"/>
</diagram>
