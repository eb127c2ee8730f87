<?xml version="1.0" encoding="UTF-8"?>
<!-- The survey of examples/deviated-well.ini as a WITSML 1.4.1.1
     trajectory object (written for stickslip's examples, issue 12). -->
<trajectorys xmlns="http://www.witsml.org/schemas/1series" version="1.4.1.1">
  <trajectory uidWell="W-1" uidWellbore="WB-1" uid="TRAJ-1">
    <nameWell>Example well</nameWell>
    <nameWellbore>Example wellbore</nameWellbore>
    <name>Definitive survey</name>
    <trajectoryStation uid="S-1">
      <typeTrajStation>tie in point</typeTrajStation>
      <md uom="ft">0</md>
      <tvd uom="ft">0</tvd>
      <incl uom="dega">0</incl>
      <azi uom="dega">0</azi>
    </trajectoryStation>
    <trajectoryStation uid="S-2">
      <typeTrajStation>MWD</typeTrajStation>
      <md uom="ft">4921.3</md>
      <tvd uom="ft">4921.3</tvd>
      <incl uom="dega">0</incl>
      <azi uom="dega">0</azi>
    </trajectoryStation>
    <trajectoryStation uid="S-3">
      <typeTrajStation>MWD</typeTrajStation>
      <md uom="ft">6889.8</md>
      <tvd uom="ft">6545.1</tvd>
      <incl uom="dega">60</incl>
      <azi uom="dega">0</azi>
    </trajectoryStation>
    <trajectoryStation uid="S-4">
      <typeTrajStation>MWD</typeTrajStation>
      <md uom="ft">8202.1</md>
      <tvd uom="ft">7201.2</tvd>
      <incl uom="dega">60</incl>
      <azi uom="dega">0</azi>
    </trajectoryStation>
    <trajectoryStation uid="S-5">
      <typeTrajStation>projected</typeTrajStation>
      <md uom="ft">8300</md>
      <tvd uom="ft">7250.2</tvd>
      <incl uom="dega">60</incl>
      <azi uom="dega">0</azi>
    </trajectoryStation>
  </trajectory>
</trajectorys>
