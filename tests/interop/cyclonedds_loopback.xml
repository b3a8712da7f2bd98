<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10 configuration of the interop test (CYCLONEDDS_URI, set by the
     ctest). tests/isolated.sh leaves loopback as the only interface, up and with
     multicast on; Cyclone would pick it by itself, this makes it explicit and keeps
     SPDP on multicast, the way Fast DDS discovers by default (239.255.0.1:7400).
     Warnings go to stderr, which the Fast DDS side echoes as "[cyclone] ...": a
     malformed or rejected message from Fast DDS shows up in the test log. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" multicast="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
