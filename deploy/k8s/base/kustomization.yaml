# mpdqn on Kubernetes: one learner (StatefulSet, checkpoints on a PersistentVolumeClaim,
# resumed after a restart), env servers (Deployment behind a headless Service: actors spread
# their sessions over its addresses) and actors (Deployment; `replicas` is the scale knob).
# Every service requires mutual TLS and a token, both from Secrets (mpdqn-tls, mpdqn-auth) that
# an overlay provides — see deploy/k8s/README.md and the example overlay.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: mpdqn
resources:
  - env-server.yaml
  - learner.yaml
  - actor.yaml
