# psplab sweep as a Kubernetes Indexed Job: 8 pods, each running one shard of the sweep and writing
# runs-I-of-8.jsonl and runs-I-of-8.json into a shared volume. How-to: deploy/README.md.
# The shard count appears twice and must agree: spec.completions and PSPLAB_SHARDS.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: psplab-results
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: psplab-sweep
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          # The project's image: `docker build -t psplab .` at the repository root, then push it to
          # a registry the cluster can pull from (or `kind load docker-image psplab:latest`).
          image: psplab:latest
          imagePullPolicy: IfNotPresent
          # The image's entry point is the psplab binary, its working directory the repository.
          args: ["sweep", "assets/sweeps/circle-start.json", "--out", "/results/circle-start", "--jobs", "2"]
          env:
            # Kubernetes sets JOB_COMPLETION_INDEX in Indexed Jobs; it is spelled out here so that
            # the shard index is visible (and works the same on clusters that only annotate the pod).
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
            - name: PSPLAB_SHARDS
              value: "8"
          resources:
            requests:
              cpu: "2"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 512Mi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: psplab-results
