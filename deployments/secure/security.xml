<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security for one participant: authentication (X.509 identity from the team's CA),
     access control (the signed governance and this identity's signed permissions) and
     encryption (AES-GCM). Add it after a transport profile, e.g.
       CYCLONEDDS_URI=file://$PWD/deployments/cyclone/lan.xml,file://$PWD/deployments/secure/security.xml
     with COMAP_SECURITY_DIR (what make-identities.sh wrote) and COMAP_IDENTITY (master, query,
     a robot id, ...) set; make-identities.sh also writes <dir>/<identity>.xml, transport and
     security in one file for --dds-profile. The plugins are named by absolute path: Debian's
     Cyclone 0.10.2 installs them outside the loader's search path. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="/usr/lib/x86_64-linux-gnu/libddsc0debian/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${COMAP_SECURITY_DIR}/ca.cert.pem</IdentityCA>
        <IdentityCertificate>file:${COMAP_SECURITY_DIR}/${COMAP_IDENTITY}.cert.pem</IdentityCertificate>
        <PrivateKey>file:${COMAP_SECURITY_DIR}/${COMAP_IDENTITY}.key.pem</PrivateKey>
      </Authentication>
      <Cryptographic>
        <Library path="/usr/lib/x86_64-linux-gnu/libddsc0debian/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
      <AccessControl>
        <Library path="/usr/lib/x86_64-linux-gnu/libddsc0debian/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${COMAP_SECURITY_DIR}/ca.cert.pem</PermissionsCA>
        <Governance>file:${COMAP_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${COMAP_SECURITY_DIR}/${COMAP_IDENTITY}.permissions.p7s</Permissions>
      </AccessControl>
    </Security>
  </Domain>
</CycloneDDS>
