# Fairway service image: the API (`fairway serve --workers 0`) and the workers
# (`fairway worker`) run from the same image; docker-compose.yml wires them to
# PostgreSQL and Redis. Benchmark hull files are not part of the image: mount
# them and point FAIRWAY_HULL_DATA at them (catalogue vessels need them).
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    OMP_NUM_THREADS=1 \
    FAIRWAY_HOME=/data \
    FAIRWAY_HULL_DATA=/hulls \
    NUMBA_CACHE_DIR=/srv/fairway/numba-cache

WORKDIR /srv/fairway
COPY pyproject.toml README.md constraints.txt ./
COPY app ./app
COPY solvers ./solvers
COPY workers ./workers
COPY migrations ./migrations
# The service extra (API, workers, figures) at the versions CI tests (constraints.txt).
# `fairway warm`: the solver's kernels compiled into the image (the first study of a container then
# takes seconds, not minutes; the seakeeping group needs hull files and is left to the worker).
RUN pip install -c constraints.txt '.[service]' \
    && useradd --system --uid 10001 --home-dir /data fairway \
    && mkdir -p /data /hulls && chown fairway /data \
    && fairway warm --only squat,panelled \
    && chown -R fairway /srv/fairway/numba-cache

USER fairway
VOLUME ["/data"]
EXPOSE 8000
ENTRYPOINT ["fairway"]
CMD ["serve", "--host", "0.0.0.0", "--port", "8000"]
