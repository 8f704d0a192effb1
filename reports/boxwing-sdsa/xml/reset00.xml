<?xml version="1.0"?>
<!-- reset00.xml: the flight condition fq export sdsa sampled this set at (fq's default condition for the set); altitude m (ISA), Mach, flight-path angle deg -->
<initialize name="reset00">
  <altitude unit="M">12880</altitude>
  <mach>0.76</mach>
  <gamma unit="DEG">0</gamma>
</initialize>
