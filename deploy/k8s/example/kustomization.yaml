# An example overlay: namespace `mpdqn`, the image you built and pushed, 8 actors, and the token
# and TLS Secrets generated from files that make-secrets.sh writes into secrets/ (never
# committed: secrets/ is in .gitignore).
#   deploy/k8s/example/make-secrets.sh && kubectl apply -k deploy/k8s/example
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: mpdqn
resources:
  - namespace.yaml
  - ../base
images:
  - name: mpdqn
    newName: registry.example.org/mpdqn
    newTag: latest
replicas:
  - name: mpdqn-actor
    count: 8
secretGenerator:
  - name: mpdqn-auth
    files:
      - token=secrets/token
  - name: mpdqn-tls
    files:
      - ca.pem=secrets/ca.pem
      - tls.crt=secrets/tls.crt
      - tls.key=secrets/tls.key
generatorOptions:
  disableNameSuffixHash: false   # a new Secret name on change rolls the pods
