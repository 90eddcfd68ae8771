<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS in SilentSwarm's secure mode (README "Security"): DDS Security with the PKI of
  deploy/security/make-pki.sh in $SWARM_SECURITY_DIR, as identity $SWARM_IDENTITY (default observer).
  Merged after the loopback configuration:

    CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml,file://$PWD/deploy/cyclonedds/security.xml

  Readers must also ask for partition "*" (secure writers publish in partitions of their own).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${SWARM_SECURITY_DIR}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${SWARM_SECURITY_DIR}/${SWARM_IDENTITY:-observer}.pem</IdentityCertificate>
        <PrivateKey>file:${SWARM_SECURITY_DIR}/${SWARM_IDENTITY:-observer}.key</PrivateKey>
        <IncludeOptionalFields>true</IncludeOptionalFields>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${SWARM_SECURITY_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${SWARM_SECURITY_DIR}/governance.smime</Governance>
        <Permissions>file:${SWARM_SECURITY_DIR}/${SWARM_IDENTITY:-observer}.smime</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
