<?xml version="1.0" encoding="UTF-8"?>
<!-- The string of examples/deviated-well.ini as a WITSML 1.4.1.1mples, issunts in the order of assembly: sequence 1 is the bit. -->
<tubulars xmlns="http://www.witsml.org/schemas/1series" version="1.4.1.1">
  <tubular uidWell="W-1" uidWellbore="WB-1" uid="BHA-1">
    nent>
  </tubular>
</tubulars>
