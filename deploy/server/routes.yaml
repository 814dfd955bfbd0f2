# The public name of one class (deploy/README.md): a Gateway API HTTPRoute, or the Ingress below
# for a cluster without Gateway API (apply one of the two). TLS ends at the gateway or the ingress
# controller; both keep a WebSocket (/ws) open for an hour and pass X-Forwarded-For/-Proto, which
# psplab believes from --trusted-proxy addresses only.
apiVersion: gateway.networking.k8s.io/v1
kind: HTTPRoute
metadata:
  name: psplab-class-a
spec:
  parentRefs:
    - name: school-gateway          # your Gateway, with an HTTPS listener for the name below
  hostnames: [class-a.psplab.example.edu]
  rules:
    - matches:
        - path: {type: PathPrefix, value: /}
      backendRefs:
        - name: psplab-class-a
          port: 80
      timeouts:
        request: "0s"               # no limit: a /ws socket stays open for the lesson
        backendRequest: "0s"
---
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: psplab-class-a
  annotations:
    # ingress-nginx: a WebSocket is an upgraded request; an idle socket is pinged every 15 s by the
    # server, so an hour without data never happens, but a lesson's socket outlives the default 60 s.
    nginx.ingress.kubernetes.io/proxy-read-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-body-size: 1m
spec:
  ingressClassName: nginx
  tls:
    - hosts: [class-a.psplab.example.edu]
      secretName: psplab-class-a-tls
  rules:
    - host: class-a.psplab.example.edu
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: psplab-class-a
                port: {name: http}
