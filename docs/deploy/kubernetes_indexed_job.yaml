# A Kubernetes Indexed Job that inspects one manifest in 4 shards, every pod writing into one
# PostgreSQL history database (docs/deploy/README.md).
#   kubectl create secret generic cadinspect-db --from-literal=url='postgresql://inspector:PASSWORD@db:5432/quality'
#   kubectl apply -f docs/deploy/kubernetes_indexed_job.yaml
# Pod k gets JOB_COMPLETION_INDEX = k and runs `cadinspect batch --shard k/4`. The manifest,
# its scans, models and tolerances, and the results folder are on the shared volume
# `cadinspect-data` (a ReadWriteMany claim); the image holds the cadinspect binary.
# completions, parallelism and the N of --shard must be the same number.
apiVersion: batch/v1
kind: Job
metadata:
  name: cadinspect-batch
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: cadinspect
          image: registry.example/cadinspect:0.1.0
          env:
            - name: CADINSPECT_DB
              valueFrom:
                secretKeyRef: {name: cadinspect-db, key: url}
            - name: CADINSPECT_CACHE_DIR
              value: /data/cache
          # Verdict exit codes (10, 20, 30) are results, not pod failures; 2, 3, 4 are.
          command: ["/bin/sh", "-c"]
          args:
            - >-
              cadinspect batch /data/manifest.csv --out /data/results --db "$CADINSPECT_DB"
              --shard "$JOB_COMPLETION_INDEX/4";
              code=$?; case $code in 0|10|20|30) exit 0;; *) exit $code;; esac
          resources:
            requests: {cpu: "2", memory: 4Gi}
            limits: {memory: 8Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: cadinspect-data}
