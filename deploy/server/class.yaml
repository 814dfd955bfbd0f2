# One class on Kubernetes (deploy/README.md): a StatefulSet with one replica (one psplab serve is
# one class; the store on its volume), the token from a Secret, and the Service the HTTPRoute or
# the Ingress (routes.yaml) sends the public name to. For another class copy this file with another
# name (psplab-class-b, its own Secret, public URL and route).
apiVersion: v1
kind: Secret
metadata:
  name: psplab-class-a
type: Opaque
stringData:
  token: change-me-to-a-long-random-token   # `openssl rand -hex 16`; the teacher's link is PUBLIC_URL/?token=…
---
apiVersion: v1
kind: Service
metadata:
  name: psplab-class-a
  labels: {app.kubernetes.io/name: psplab, psplab.class: class-a}
spec:
  selector: {app.kubernetes.io/name: psplab, psplab.class: class-a}
  ports:
    - name: http
      port: 80
      targetPort: http
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: psplab-class-a
  labels: {app.kubernetes.io/name: psplab, psplab.class: class-a}
spec:
  serviceName: psplab-class-a
  replicas: 1                      # one replica = one class: the sessions live in this process
  selector:
    matchLabels: {app.kubernetes.io/name: psplab, psplab.class: class-a}
  template:
    metadata:
      labels: {app.kubernetes.io/name: psplab, psplab.class: class-a}
    spec:
      terminationGracePeriodSeconds: 30   # SIGTERM: the final checkpoint of every session, then exit
      securityContext:
        runAsUser: 999                    # the image's psplab user (the first `useradd --system` of debian:bookworm)
        runAsGroup: 999
        runAsNonRoot: true
        fsGroup: 999                      # the volume writable by it
      containers:
        - name: psplab
          image: psplab:latest            # `docker build -t psplab .`; push it and edit this
          env:
            - name: PSPLAB_TOKEN
              valueFrom: {secretKeyRef: {name: psplab-class-a, key: token}}
          args:
            - serve
            - --host
            - 0.0.0.0
            - --port
            - "8080"
            - --web
            - /opt/psplab/web
            - --demos
            - /opt/psplab/assets/scenarios
            - --data
            - /data
            - --token
            - $(PSPLAB_TOKEN)
            - --public-url
            - https://class-a.psplab.example.edu/
            - --trusted-proxy
            - 10.244.0.0/16              # the cluster's pod range (the gateway's or ingress controller's pods)
            - --max-sessions
            - "40"
          ports:
            - name: http
              containerPort: 8080
          readinessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 5
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 6
          # docs/load.md ("A class on one machine"): 40 students and the main session hold about
          # 35 MiB each (1.4 GiB); the simulation thread takes one CPU of its own (pinned with
          # --loop-cpu auto), the I/O thread most of another at 30 students.
          resources:
            requests: {cpu: "2", memory: 1536Mi}
            limits: {cpu: "2", memory: 2Gi}   # whole CPUs, requests = limits: the static CPU manager pins them
          securityContext:
            allowPrivilegeEscalation: false
            capabilities:
              drop: [ALL]
              add: [SYS_NICE]            # SCHED_FIFO for the simulation thread (README, "--cap-add SYS_NICE")
          volumeMounts:
            - name: data
              mountPath: /data
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 1Gi}
