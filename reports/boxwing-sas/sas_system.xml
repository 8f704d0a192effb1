<?xml version="1.0"?>
<!-- fq 0.1.0 sas: boxwing (data/boxwing.xml) at 12880.0 m, Mach 0.7600; target Level 1, margin 10 %, reached: true.
     Law: surface command += gain x sensed signal (gains in normalised command per rad/s or rad).
     Wiring: load it with <system file="sas_system"/> and add <input>fq-sas/elevator-cmd-norm</input>
     (aileron, rudder likewise) to each surface channel's command summer.
     alpha and beta are fed back as deviations from the trim (alpha0 0.061086 rad, beta0 0.000000 rad). -->
<system name="fq-sas">
  <channel name="fq-sas sensors">
    <lag_filter name="fq-sas/q-sensed">
      <input>velocities/q-rad_sec</input>
      <c1>50.0</c1>
    </lag_filter>
    <lag_filter name="fq-sas/r-sensed">
      <input>velocities/r-rad_sec</input>
      <c1>50.0</c1>
    </lag_filter>
    <lag_filter name="fq-sas/p-sensed">
      <input>velocities/p-rad_sec</input>
      <c1>50.0</c1>
    </lag_filter>
    <summer name="fq-sas/beta-deviation">
      <input>aero/beta-rad</input>
      <bias>-0.0</bias>
    </summer>
    <lag_filter name="fq-sas/beta-sensed">
      <input>fq-sas/beta-deviation</input>
      <c1>50.0</c1>
    </lag_filter>
    <summer name="fq-sas/alpha-deviation">
      <input>aero/alpha-rad</input>
      <bias>-0.06108644623156713</bias>
    </summer>
    <lag_filter name="fq-sas/alpha-sensed">
      <input>fq-sas/alpha-deviation</input>
      <c1>50.0</c1>
    </lag_filter>
  </channel>
  <channel name="fq-sas loops">
    <pure_gain name="fq-sas/pitch-damper">
      <input>fq-sas/q-sensed</input>
      <gain>0.9269665262916967</gain>
    </pure_gain>
    <washout_filter name="fq-sas/r-washed">
      <input>fq-sas/r-sensed</input>
      <c1>0.25</c1>
    </washout_filter>
    <pure_gain name="fq-sas/yaw-damper">
      <input>fq-sas/r-washed</input>
      <gain>0.5571580664102074</gain>
    </pure_gain>
    <pure_gain name="fq-sas/roll-damper">
      <input>fq-sas/p-sensed</input>
      <gain>-0.7301992607402914</gain>
    </pure_gain>
    <pure_gain name="fq-sas/sideslip">
      <input>fq-sas/beta-sensed</input>
      <gain>0.02678625406799398</gain>
    </pure_gain>
    <pure_gain name="fq-sas/alpha">
      <input>fq-sas/alpha-sensed</input>
      <gain>-2.216218589666778</gain>
    </pure_gain>
    <summer name="fq-sas/elevator-sum">
      <input>fq-sas/pitch-damper</input>
      <input>fq-sas/alpha</input>
    </summer>
    <lag_filter name="fq-sas/elevator-actuator">
      <input>fq-sas/elevator-sum</input>
      <c1>20.0</c1>
      <output>fq-sas/elevator-cmd-norm</output>
    </lag_filter>
    <summer name="fq-sas/rudder-sum">
      <input>fq-sas/yaw-damper</input>
      <input>fq-sas/sideslip</input>
    </summer>
    <lag_filter name="fq-sas/rudder-actuator">
      <input>fq-sas/rudder-sum</input>
      <c1>20.0</c1>
      <output>fq-sas/rudder-cmd-norm</output>
    </lag_filter>
    <summer name="fq-sas/aileron-sum">
      <input>fq-sas/roll-damper</input>
    </summer>
    <lag_filter name="fq-sas/aileron-actuator">
      <input>fq-sas/aileron-sum</input>
      <c1>20.0</c1>
      <output>fq-sas/aileron-cmd-norm</output>
    </lag_filter>
  </channel>
</system>
