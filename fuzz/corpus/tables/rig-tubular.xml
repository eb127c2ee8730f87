<?xml version="1.0" encoding="UTF-8"?>
<!-- The string of examples/deviated-well.ini as a WITSML 1.4.1.1 tubular
     object (written for stickslip's examples, issue 12). WITSML numbers the
     components in the order of assembly: sequence 1 is the bit. -->
<tubulars xmlns="http://www.witsml.org/schemas/1series" version="1.4.1.1">
  <tubular uidWell="W-1" uidWellbore="WB-1" uid="BHA-1">
    <nameWell>Example well</nameWell>
    <nameWellbore>Example wellbore</nameWellbore>
    <name>Drilling assembly 8 1/2 in</name>
    <typeTubularAssy>drilling</typeTubularAssy>
    <tubularComponent uid="TC-1">
      <typeTubularComp>bit</typeTubularComp>
      <sequence>1</sequence>
      <description>PDC bit 8 1/2 in</description>
      <id uom="in">0</id>
      <od uom="in">8.5</od>
      <len uom="ft">1.2</len>
    </tubularComponent>
    <tubularComponent uid="TC-2">
      <typeTubularComp>drill collar</typeTubularComp>
      <sequence>2</sequence>
      <description>drill collars 8 in</description>
      <id uom="in">2.8125</id>
      <od uom="in">8</od>
      <len uom="ft">754.6</len>
      <wtPerLen uom="lbm/ft">150</wtPerLen>
      <typeMaterial>steel</typeMaterial>
    </tubularComponent>
    <tubularComponent uid="TC-3">
      <typeTubularComp>drill pipe</typeTubularComp>
      <sequence>3</sequence>
      <description>drill pipe 5 1/2 in</description>
      <id uom="in">4.778</id>
      <od uom="in">5.5</od>
      <len uom="ft">7447.5</len>
      <wtPerLen uom="lbm/ft">21.9</wtPerLen>
      <typeMaterial>steel</typeMaterial>
    </tubularComponent>
  </tubular>
</tubulars>
