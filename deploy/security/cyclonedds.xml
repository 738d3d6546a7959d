<?xml version="1.0" encoding="UTF-8" ?>
<!-- DDS Security for one plan3d identity, a template: tools/make-security writes one filled-in
     copy per identity, DIR/IDENTITY/cyclonedds.xml (@PLUGIN_DIR@: where Debian's libddsc0debian
     keeps Cyclone's builtin plugins; @DIR@: the station's folder; @IDENTITY@: the identity).
     It holds security only: put it after a network configuration in CYCLONEDDS_URI, e.g.
       CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml,file://DIR/planner/cyclonedds.xml
     Cyclone merges the two (docs/DDS.md, "DDS Security"). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Security>
      <Authentication>
        <Library path="@PLUGIN_DIR@/libdds_security_auth.so" initFunction="init_authentication"
                 finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:@DIR@/ca.pem</IdentityCA>
        <IdentityCertificate>file:@DIR@/@IDENTITY@/cert.pem</IdentityCertificate>
        <PrivateKey>file:@DIR@/@IDENTITY@/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="@PLUGIN_DIR@/libdds_security_ac.so" initFunction="init_access_control"
                 finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:@DIR@/ca.pem</PermissionsCA>
        <Governance>file:@DIR@/governance.p7s</Governance>
        <Permissions>file:@DIR@/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="@PLUGIN_DIR@/libdds_security_crypto.so" initFunction="init_crypto"
                 finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
