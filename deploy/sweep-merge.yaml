# Joins the shards of deploy/sweep-job.yaml once every pod has completed, and ranks the runs by
# the steady tool-error RMS: `kubectl logs job/psplab-sweep-merge`. How-to: deploy/README.md.
apiVersion: batch/v1
kind: Job
metadata:
  name: psplab-sweep-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: psplab:latest
          imagePullPolicy: IfNotPresent
          args: ["sweep-merge", "/results/circle-start", "--out", "/results/circle-start/merged.jsonl",
                 "--rank", "steady.rms_mm", "--top", "10"]
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: psplab-results
